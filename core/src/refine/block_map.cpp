#include "block_map.hpp"

#include <algorithm>

namespace contactid::refinement {

BlockMap block_map(const SampleRows& s, const std::vector<double>& values) {
  BlockMap map;
  const std::vector<YPartial> partials = y_partials(s.y, values);
  for (const YPartial& p : partials)
    if (std::find(map.touched.begin(), map.touched.end(), p.block) == map.touched.end())
      map.touched.push_back(p.block);
  for (const TiltColumn& c : s.tilts) map.touched.push_back(c.block);
  map.dy = Eigen::MatrixXd::Zero(s.A.cols(), static_cast<Eigen::Index>(map.touched.size()));
  for (const YPartial& p : partials) {
    const auto col =
        std::find(map.touched.begin(), map.touched.end(), p.block) - map.touched.begin();
    map.dy(p.entry, col) += p.value;
  }
  return map;
}

void scatter_add(const std::vector<std::size_t>& touched, const Eigen::MatrixXd& local,
                 Eigen::MatrixXd& total) {
  for (std::size_t a = 0; a < touched.size(); ++a)
    for (std::size_t b = 0; b < touched.size(); ++b)
      total(static_cast<Eigen::Index>(touched[a]), static_cast<Eigen::Index>(touched[b])) +=
          local(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
}

}  // namespace contactid::refinement
