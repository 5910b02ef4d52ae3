#include "contactid/closure/state_system.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace contactid {

std::vector<std::string> StateModel::global_parameters() const {
  std::vector<std::string> out;
  for (const auto& c : contacts)
    for (const auto& p : c.parameters)
      if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  return out;
}

bool StateModel::only_exact_conditions() const {
  return !contacts.empty() &&
         std::all_of(
             contacts.begin(), contacts.end(),
             [](const BoundContact& c) { return c.descriptor().exact_residual_count > 0; }) &&
         global_parameters().empty() && local_unknowns().empty();
}

std::vector<std::string> StateModel::exact_parameters() const {
  std::vector<std::string> out;
  for (const BoundContact& c : contacts) {
    const PluginDescriptor& d = c.descriptor();
    for (std::uint32_t j = 0; j < d.exact_parameter_count; ++j)
      if (std::find(out.begin(), out.end(), d.exact_parameters[j]) == out.end())
        out.emplace_back(d.exact_parameters[j]);
  }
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

namespace {

// One contact's rows at every pose of a run of samples: the counts, and the
// 3 x width blocks of a and 3-vectors of b one after another (width: the
// contact's parameters and constant coordinates). Rows past a pose's count
// are not read.
struct ContactRowsAlong {
  Eigen::Index width = 0;
  std::vector<int> count;
  std::vector<double> a_data;
  std::vector<double> b;

  void fill(const BoundContact& contact, std::span<const PoseMatrix> poses, ContactRows& scratch) {
    width =
        static_cast<Eigen::Index>(contact.parameters.size() + contact.constant_coordinates.size());
    const std::size_t block = 3 * static_cast<std::size_t>(width);
    count.assign(poses.size(), 0);
    a_data.resize(poses.size() * block);
    b.resize(3 * poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      contact_rows(contact, poses[i], scratch);
      count[i] = scratch.count;
      if (scratch.count == 0) continue;
      Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic>>(a_data.data() + i * block, 3, width) =
          scratch.a;
      Eigen::Map<Eigen::Vector3d>(b.data() + 3 * i) = scratch.b;
    }
  }

  Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> a(std::size_t i) const {
    return {a_data.data() + i * 3 * static_cast<std::size_t>(width), 3, width};
  }
};

}  // namespace

struct StateRowsAlong::Contacts {
  std::vector<ContactRowsAlong> of;
};

StateRowsAlong::StateRowsAlong(const StateModel& state, std::span<const PoseMatrix> poses)
    : samples_(poses.size()) {
  auto contacts = std::make_shared<Contacts>();
  contacts->of.resize(state.contacts.size());
  ContactRows scratch;
  for (std::size_t c = 0; c < state.contacts.size(); ++c)
    contacts->of[c].fill(state.contacts[c], poses, scratch);
  contacts_ = std::move(contacts);
}

namespace {

// One row of the state's system, as the builders receive it: the columns it
// touches and A's and Z's values there, b, the row's kind and sample.
struct StateRow {
  std::vector<Eigen::Index> columns;
  std::vector<double> a, z;
  double b = 0.0;
  int kind = 0, sample = 0;
};

// Where each contact's parameters and constant coordinates go in the layout.
struct ContactColumns {
  std::vector<std::vector<Eigen::Index>> param_col;
  std::vector<std::size_t> local_offset;
};

ContactColumns contact_columns(const StateModel& state, const StateLayout& layout) {
  ContactColumns out;
  out.param_col.resize(state.contacts.size());
  out.local_offset.resize(state.contacts.size());
  std::size_t offset = 0;
  for (std::size_t c = 0; c < state.contacts.size(); ++c) {
    for (const auto& p : state.contacts[c].parameters)
      out.param_col[c].push_back(static_cast<Eigen::Index>(
          std::find(layout.globals.begin(), layout.globals.end(), p) - layout.globals.begin()));
    out.local_offset[c] = offset;
    offset += state.contacts[c].constant_coordinates.size();
  }
  return out;
}

// Calls sink(row) for every row of segment s of the layout, whose samples
// are `count` poses from pose `first` of the contacts' rows `along`. Every
// sample's rows first, so that each row's instrument can be made from the
// same rows of the segment's samples before and after it.
template <class Sink>
void segment_rows(const StateModel& state, const StateLayout& layout, const ContactColumns& columns,
                  std::size_t s, const std::vector<ContactRowsAlong>& along, std::size_t first,
                  std::size_t count, std::size_t first_sample_id, bool with_z, StateRow& row,
                  Sink&& sink) {
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t at = first + i;
    for (std::size_t c = 0; c < state.contacts.size(); ++c) {
      const auto& contact = state.contacts[c];
      const ContactRowsAlong& rows = along[c];
      const int n = rows.count[at];
      const bool before = i > 0 && rows.count[at - 1] == n;
      const bool after = i + 1 < count && rows.count[at + 1] == n;
      const auto own = rows.a(at);
      const std::size_t P = contact.parameters.size();
      for (int r = 0; r < n; ++r) {
        // The row's instrument: the mean of the same row before and after,
        // or the one neighbour there is, or the row itself.
        auto z = [&](Eigen::Index j) {
          if (before && after) return 0.5 * (rows.a(at - 1)(r, j) + rows.a(at + 1)(r, j));
          if (before) return rows.a(at - 1)(r, j);
          if (after) return rows.a(at + 1)(r, j);
          return own(r, j);
        };
        row.columns.clear();
        row.a.clear();
        row.z.clear();
        const std::size_t width = P + contact.constant_coordinates.size();
        for (std::size_t j = 0; j < width; ++j) {
          const auto jj = static_cast<Eigen::Index>(j);
          row.columns.push_back(j < P ? columns.param_col[c][j]
                                      : static_cast<Eigen::Index>(layout.local_column(
                                            s, columns.local_offset[c] + j - P)));
          row.a.push_back(own(r, jj));
          if (with_z) row.z.push_back(z(jj));
        }
        row.b = rows.b[3 * at + static_cast<std::size_t>(r)];
        row.kind = static_cast<int>(c * 3 + static_cast<std::size_t>(r));
        row.sample = static_cast<int>(first_sample_id + i);
        sink(row);
      }
    }
  }
}

// Calls sink(row) for every row of the state over the segments, in order:
// each contact's rows of a segment in one block (a heap block per sample
// cost more than the rows), reused from segment to segment.
template <class Sink>
void for_each_row(const StateModel& state, const StateLayout& layout,
                  std::span<const SegmentPoses> segments, bool with_z, Sink&& sink) {
  const ContactColumns columns = contact_columns(state, layout);
  std::vector<ContactRowsAlong> rows(state.contacts.size());
  ContactRows scratch;
  StateRow row;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const auto& seg = segments[s];
    for (std::size_t c = 0; c < state.contacts.size(); ++c)
      rows[c].fill(state.contacts[c], seg.poses, scratch);
    segment_rows(state, layout, columns, s, rows, 0, seg.poses.size(), seg.first_sample_id, with_z,
                 row, sink);
  }
}

std::size_t most_rows(const StateModel& state, std::span<const SegmentPoses> segments) {
  std::size_t rows = 0;
  for (const auto& seg : segments)
    for (const auto& c : state.contacts) rows += seg.poses.size() * c.rows_per_sample();
  return rows;
}

}  // namespace

LinearSystem build_state_system(const StateModel& state, std::span<const SegmentPoses> segments,
                                Instruments instruments) {
  const bool with_z = instruments == Instruments::made;
  const StateLayout layout = state_layout(state, segments.size());
  const std::size_t max_rows = most_rows(state, segments);
  LinearSystem sys;
  sys.unknowns = layout.names();
  sys.A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(max_rows),
                                static_cast<Eigen::Index>(layout.unknown_count()));
  sys.b.resize(static_cast<Eigen::Index>(max_rows));
  sys.row_kind.reserve(max_rows);
  sys.row_sample.reserve(max_rows);
  if (with_z) sys.Z = Eigen::MatrixXd::Zero(sys.A.rows(), sys.A.cols());
  Eigen::Index i = 0;
  for_each_row(state, layout, segments, with_z, [&](const StateRow& row) {
    // A parameter two contacts share sits in one column of each one's rows.
    for (std::size_t q = 0; q < row.columns.size(); ++q) {
      sys.A(i, row.columns[q]) += row.a[q];
      if (with_z) sys.Z(i, row.columns[q]) += row.z[q];
    }
    sys.b(i) = row.b;
    sys.row_kind.push_back(row.kind);
    sys.row_sample.push_back(row.sample);
    ++i;
  });
  sys.A.conservativeResize(i, Eigen::NoChange);
  if (with_z) sys.Z.conservativeResize(i, Eigen::NoChange);
  sys.b.conservativeResize(i);
  return sys;
}

namespace {

// The blocks of the rows that for_rows(sink) hands to sink, in order.
template <class ForRows>
BlockSystem blocks_of_rows(const StateLayout& layout, bool with_z, ForRows&& for_rows) {
  // The rows' entries, one after another (a few per row), then the blocks.
  std::vector<Eigen::Index> columns;
  std::vector<double> a, z;
  std::vector<std::size_t> start{0};
  std::vector<double> b;
  BlockSystem sys;
  sys.cols = static_cast<Eigen::Index>(layout.unknown_count());
  sys.unknowns = layout.names();
  sys.instruments = with_z;
  for_rows([&](const StateRow& row) {
    columns.insert(columns.end(), row.columns.begin(), row.columns.end());
    a.insert(a.end(), row.a.begin(), row.a.end());
    z.insert(z.end(), row.z.begin(), row.z.end());
    start.push_back(columns.size());
    b.push_back(row.b);
    sys.row_kind.push_back(row.kind);
    sys.row_sample.push_back(row.sample);
  });
  sys.b = Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size()));
  assemble_blocks(sys, [&](Eigen::Index i, RowEntries& row) {
    const std::size_t first = start[static_cast<std::size_t>(i)],
                      last = start[static_cast<std::size_t>(i) + 1];
    // Entries in one column (a parameter shared by the row's contact) add up.
    for (std::size_t e = first; e < last; ++e) {
      const auto at = std::find(row.columns.begin(), row.columns.end(), columns[e]);
      if (at != row.columns.end()) {
        const auto q = static_cast<std::size_t>(at - row.columns.begin());
        row.a[q] += a[e];
        if (with_z) row.z[q] += z[e];
        continue;
      }
      row.columns.push_back(columns[e]);
      row.a.push_back(a[e]);
      if (with_z) row.z.push_back(z[e]);
    }
  });
  return sys;
}

}  // namespace

BlockSystem build_state_blocks(const StateModel& state, std::span<const SegmentPoses> segments,
                               Instruments instruments) {
  const bool with_z = instruments == Instruments::made;
  const StateLayout layout = state_layout(state, segments.size());
  return blocks_of_rows(layout, with_z,
                        [&](auto&& sink) { for_each_row(state, layout, segments, with_z, sink); });
}

BlockSystem build_state_blocks(const StateModel& state, const StateRowsAlong& along,
                               std::size_t first, std::size_t count, std::size_t first_sample_id,
                               Instruments instruments) {
  if (along.contacts_->of.size() != state.contacts.size())
    throw std::invalid_argument("build_state_blocks: rows of another state");
  if (first > along.samples() || count > along.samples() - first)
    throw std::invalid_argument("build_state_blocks: samples " + std::to_string(first) + " + " +
                                std::to_string(count) + " beyond the " +
                                std::to_string(along.samples()) + " evaluated");
  const bool with_z = instruments == Instruments::made;
  const StateLayout layout = state_layout(state, 1);
  const ContactColumns columns = contact_columns(state, layout);
  StateRow row;
  return blocks_of_rows(layout, with_z, [&](auto&& sink) {
    segment_rows(state, layout, columns, 0, along.contacts_->of, first, count, first_sample_id,
                 with_z, row, sink);
  });
}

}  // namespace contactid
