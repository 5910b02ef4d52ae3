// Agreement between two segmentations, on sequences counted by hand.
#include "contactid/segment/agreement.hpp"

#include <gtest/gtest.h>

namespace contactid {
namespace {

using Seq = std::vector<std::string>;

TEST(Agreement, CountsSamplesConfusionAndOffsets) {
  const Seq manual = {"free", "free", "c1", "c1", "c1", "c2", "c2", "free"};
  const Seq automatic = {"free", "c1", "c1", "c1", "c1", "c1", "c2", "free"};
  const Agreement a = compare_segmentations({automatic}, {manual});
  EXPECT_EQ(a.samples, 8u);
  EXPECT_EQ(a.agreeing, 6u);
  EXPECT_EQ(a.confusion.at("free").at("c1"), 1u);
  EXPECT_EQ(a.confusion.at("c2").at("c1"), 1u);
  EXPECT_DOUBLE_EQ(a.fraction_over({"c1", "c2"}), 4.0 / 5.0);
  ASSERT_EQ(a.boundaries.size(), 3u);
  EXPECT_EQ(a.boundaries[0].offset, -1);  // free -> c1 one sample early
  EXPECT_EQ(a.boundaries[1].offset, 1);   // c1 -> c2 one sample late
  EXPECT_EQ(a.boundaries[2].offset, 0);
  EXPECT_EQ(a.worst_offset(), 1);
}

TEST(Agreement, BoundaryWithoutItsChangeIsUnmatched) {
  const Seq manual = {"free", "c1", "c1", "c2", "c2"};
  const Seq automatic = {"free", "c1", "c1", "c1", "c1"};
  const Agreement a = compare_segmentations({automatic}, {manual});
  ASSERT_EQ(a.boundaries.size(), 2u);
  EXPECT_FALSE(a.boundaries[1].offset.has_value());
  EXPECT_FALSE(a.worst_offset().has_value());
}

TEST(Agreement, InputsOfDifferentLengthsAreRefused) {
  EXPECT_THROW(compare_segmentations({{"free"}}, {{"free", "c1"}}), std::invalid_argument);
}

}  // namespace
}  // namespace contactid
