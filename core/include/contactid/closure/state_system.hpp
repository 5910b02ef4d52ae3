// The linear system of one contact state over one or more segments (windows
// or whole labelled intervals, possibly from several trials): the state's
// contacts share their global parameters by name across everything; each
// segment has its own copy of the contacts' window constants.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "contactid/closure/bound_contact.hpp"
#include "contactid/pose.hpp"
#include "contactid/solve/block_system.hpp"
#include "contactid/solve/linear_system.hpp"

namespace contactid {

/// The contacts active together in one state (c23 = {c2, c3}).
struct StateModel {
  std::string name;
  std::vector<BoundContact> contacts;

  /// Global parameters of all contacts, in first-use order, without repeats.
  std::vector<std::string> global_parameters() const;
  /// Local unknowns of one segment: the contacts' local_names() concatenated.
  std::vector<std::string> local_unknowns() const;
  /// Every contact has an exact condition (ContactModel::exact_residual) and
  /// the state has no unknowns at all (no global parameters, no window
  /// constants) for rows to determine: the peg's c4, the tip rim on the hole
  /// rim. The segmentation and the stream score such a state by its exact
  /// conditions, the two passes skip it, the refinement uses them.
  bool only_exact_conditions() const;
  /// The global parameters the contacts' exact conditions read, each once, in
  /// the order of first use.
  std::vector<std::string> exact_parameters() const;
};

/// A run of consecutive samples; sample_ids are global ids used to cluster rows.
struct SegmentPoses {
  std::span<const PoseMatrix> poses;
  std::size_t first_sample_id = 0;
};

/// Column layout: the globals first, then for each segment its locals. Local
/// names carry the segment index: "c2.x[1]".
struct StateLayout {
  std::vector<std::string> globals;
  std::vector<std::string> locals;  ///< per segment, without the index suffix
  std::size_t segments = 0;

  std::size_t unknown_count() const { return globals.size() + segments * locals.size(); }
  std::size_t local_column(std::size_t segment, std::size_t local) const {
    return globals.size() + segment * locals.size() + local;
  }
  std::vector<std::string> names() const;
};

StateLayout state_layout(const StateModel& state, std::size_t segments);

/// Whether build_state_system also makes the instruments Z (for the mixed
/// LS-TLS and IV solvers); the window scoring reads A and b only, and Z is
/// as large as A.
enum class Instruments { made, omitted };

/// Builds b = A x for the state over the segments. Samples where a contact is
/// undefined contribute no rows for that contact. With Instruments::omitted,
/// Z is left empty.
LinearSystem build_state_system(const StateModel& state, std::span<const SegmentPoses> segments,
                                Instruments instruments = Instruments::made);

/// The same system by row blocks (contactid/solve/block_system.hpp), never
/// dense: what the estimation over many segments solves (its dense A and Z
/// grow as the square of the log length).
BlockSystem build_state_blocks(const StateModel& state, std::span<const SegmentPoses> segments,
                               Instruments instruments = Instruments::made);

/// The state's contacts' rows at every pose of a run of samples, evaluated
/// once: the systems of many overlapping windows of the run (the report's
/// per-window estimates, each sample in window / stride of them) are then
/// built without calling the plugins again. Copies share the rows.
class StateRowsAlong {
 public:
  StateRowsAlong(const StateModel& state, std::span<const PoseMatrix> poses);
  std::size_t samples() const { return samples_; }

 private:
  friend BlockSystem build_state_blocks(const StateModel&, const StateRowsAlong&, std::size_t,
                                        std::size_t, std::size_t, Instruments);
  struct Contacts;
  std::shared_ptr<const Contacts> contacts_;
  std::size_t samples_ = 0;
};

/// build_state_blocks of the one segment of `count` poses from pose `first`
/// of `along` (its first sample id `first_sample_id`), from the rows
/// evaluated there: the same system to the bit, instruments included (a
/// row's neighbours are those inside the segment).
/// \throw std::invalid_argument when `along` is of another state (another
/// number of contacts) or the samples run past it.
BlockSystem build_state_blocks(const StateModel& state, const StateRowsAlong& along,
                               std::size_t first, std::size_t count, std::size_t first_sample_id,
                               Instruments instruments = Instruments::made);

}  // namespace contactid
