#include "contactid/closure/state_system.hpp"

#include <algorithm>

namespace contactid {

std::vector<std::string> StateModel::global_parameters() const {
  std::vector<std::string> out;
  for (const auto& c : contacts)
    for (const auto& p : c.parameters)
      if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  return out;
}

std::vector<std::string> StateModel::local_unknowns() const {
  std::vector<std::string> out;
  for (const auto& c : contacts) {
    auto names = c.local_names();
    out.insert(out.end(), names.begin(), names.end());
  }
  return out;
}

std::vector<std::string> StateLayout::names() const {
  std::vector<std::string> out = globals;
  for (std::size_t s = 0; s < segments; ++s)
    for (const auto& l : locals)
      out.push_back(segments == 1 ? l : l + "[" + std::to_string(s) + "]");
  return out;
}

StateLayout state_layout(const StateModel& state, std::size_t segments) {
  return StateLayout{state.global_parameters(), state.local_unknowns(), segments};
}

LinearSystem build_state_system(const StateModel& state, std::span<const SegmentPoses> segments) {
  const StateLayout layout = state_layout(state, segments.size());
  // Column of each contact's parameter and of each of its constant coordinates.
  std::vector<std::vector<std::size_t>> param_col(state.contacts.size());
  std::vector<std::size_t> local_offset(state.contacts.size());
  std::size_t offset = 0;
  for (std::size_t c = 0; c < state.contacts.size(); ++c) {
    for (const auto& p : state.contacts[c].parameters)
      param_col[c].push_back(static_cast<std::size_t>(
          std::find(layout.globals.begin(), layout.globals.end(), p) - layout.globals.begin()));
    local_offset[c] = offset;
    offset += state.contacts[c].constant_coordinates.size();
  }

  std::size_t max_rows = 0;
  for (const auto& seg : segments)
    for (const auto& c : state.contacts) max_rows += seg.poses.size() * c.rows_per_sample();

  LinearSystem sys;
  sys.unknowns = layout.names();
  sys.A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(max_rows),
                                static_cast<Eigen::Index>(layout.unknown_count()));
  sys.b.resize(static_cast<Eigen::Index>(max_rows));
  sys.row_kind.reserve(max_rows);
  sys.row_sample.reserve(max_rows);

  sys.Z = Eigen::MatrixXd::Zero(sys.A.rows(), sys.A.cols());
  Eigen::Index row = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const auto& seg = segments[s];
    // Every sample's rows first, so that each row's instrument can be made
    // from the same rows of the samples before and after it.
    std::vector<std::vector<ContactRows>> rows(state.contacts.size(),
                                               std::vector<ContactRows>(seg.poses.size()));
    for (std::size_t c = 0; c < state.contacts.size(); ++c)
      for (std::size_t i = 0; i < seg.poses.size(); ++i)
        contact_rows(state.contacts[c], seg.poses[i], rows[c][i]);
    for (std::size_t i = 0; i < seg.poses.size(); ++i) {
      for (std::size_t c = 0; c < state.contacts.size(); ++c) {
        const auto& contact = state.contacts[c];
        const ContactRows& own = rows[c][i];
        const ContactRows* before =
            i > 0 && rows[c][i - 1].count == own.count ? &rows[c][i - 1] : nullptr;
        const ContactRows* after = i + 1 < seg.poses.size() && rows[c][i + 1].count == own.count
                                       ? &rows[c][i + 1]
                                       : nullptr;
        const std::size_t P = contact.parameters.size();
        for (int r = 0; r < own.count; ++r, ++row) {
          Eigen::RowVectorXd z = own.a.row(r);
          if (before && after)
            z = 0.5 * (before->a.row(r) + after->a.row(r));
          else if (before)
            z = before->a.row(r);
          else if (after)
            z = after->a.row(r);
          for (std::size_t j = 0; j < P; ++j) {
            sys.A(row, param_col[c][j]) += own.a(r, j);
            sys.Z(row, param_col[c][j]) += z(j);
          }
          for (std::size_t j = 0; j < contact.constant_coordinates.size(); ++j) {
            const auto col = layout.local_column(s, local_offset[c] + j);
            sys.A(row, col) = own.a(r, P + j);
            sys.Z(row, col) = z(P + j);
          }
          sys.b(row) = own.b(r);
          sys.row_kind.push_back(static_cast<int>(c * 3 + r));
          sys.row_sample.push_back(static_cast<int>(seg.first_sample_id + i));
        }
      }
    }
  }
  sys.A.conservativeResize(row, Eigen::NoChange);
  sys.Z.conservativeResize(row, Eigen::NoChange);
  sys.b.conservativeResize(row);
  return sys;
}

}  // namespace contactid
