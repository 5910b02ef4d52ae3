// The window scoring's rows (state_rows) are the closure system's A and b,
// built without the instruments Z the scoring never reads.
#include "contactid/segment/state_rows.hpp"

#include <gtest/gtest.h>

#include "noisy_insertion.hpp"
#include "peg_support.hpp"

namespace contactid {
namespace {

TEST(StateRows, WithoutInstrumentsTheRowsAreTheSameToTheBit) {
  const auto log = to_matrices(sim::simulate(test::noisy_insertion(2, 2)).trajectory);
  const std::span<const PoseMatrix> all(log);
  const SegmentPoses parts[2] = {{all.subspan(0, 300), 0}, {all.subspan(300), 300}};
  for (const StateModel& state : test::task_states(test::example_task())) {
    if (state.contacts.empty()) continue;
    const LinearSystem made = build_state_system(state, parts);
    const LinearSystem omitted = build_state_system(state, parts, Instruments::omitted);
    ASSERT_GT(made.rows(), 0) << state.name;
    EXPECT_EQ(made.Z.rows(), made.A.rows()) << state.name;
    EXPECT_EQ(omitted.Z.size(), 0) << state.name;
    EXPECT_TRUE(made.A == omitted.A) << state.name;
    EXPECT_TRUE(made.b == omitted.b) << state.name;
    EXPECT_EQ(made.row_kind, omitted.row_kind) << state.name;
    EXPECT_EQ(made.row_sample, omitted.row_sample) << state.name;
    EXPECT_EQ(made.unknowns, omitted.unknowns) << state.name;

    const StateRows rows = state_rows(state, all);
    const SegmentPoses one{all, 0};
    const LinearSystem whole = build_state_system(state, std::span<const SegmentPoses>(&one, 1));
    EXPECT_TRUE(rows.A == whole.A) << state.name;
    EXPECT_TRUE(rows.b == whole.b) << state.name;
    EXPECT_EQ(rows.offset.back(), whole.rows()) << state.name;
  }
}

}  // namespace
}  // namespace contactid
