// Durations in seconds resolved at the inputs' sampling rate
// (task/sample_durations.hpp).
#include <gtest/gtest.h>

#include "contactid/errors.hpp"
#include "contactid/task/sample_durations.hpp"

namespace contactid {
namespace {

Trajectory sampled(const std::string& source, double period, std::size_t n, double t0 = 0.0) {
  Trajectory t;
  t.source = source;
  for (std::size_t i = 0; i < n; ++i) {
    PoseSample s;
    s.t = t0 + period * static_cast<double>(i);
    s.line = i + 2;
    t.samples.push_back(s);
  }
  return t;
}

TEST(SampleDurations, MedianStepIgnoresGapsAndJitter) {
  Trajectory t = sampled("a.csv", 0.001, 1000);
  for (std::size_t i = 500; i < t.size(); ++i) t.samples[i].t += 0.5;  // one gap of 0.5 s
  for (std::size_t i = 0; i < t.size(); i += 3) t.samples[i].t += 2e-5;
  EXPECT_NEAR(*median_step(t), 0.001, 1e-12);
  EXPECT_FALSE(median_step(sampled("b.csv", 0.001, 1)).has_value());
}

TEST(SampleDurations, WindowAndSegmentInSecondsBecomeSamples) {
  SegmentationSettings s;
  s.window_seconds = 0.6;
  s.min_segment_seconds = 0.2;
  const SegmentationSettings at50 = at_sample_period(s, 1.0 / 50.0);
  EXPECT_EQ(at50.window, 30u);
  EXPECT_EQ(at50.min_segment_samples, 10u);
  const SegmentationSettings at1k = at_sample_period(s, 1.0 / 1000.0);
  EXPECT_EQ(at1k.window, 600u);
  EXPECT_EQ(at1k.min_segment_samples, 200u);
  // Rounded, never below what the engines need.
  EXPECT_EQ(at_sample_period(s, 1.0).window, 2u);
  EXPECT_EQ(at_sample_period(s, 1.0).min_segment_samples, 1u);
  s.window_seconds = 0.63;
  EXPECT_EQ(at_sample_period(s, 0.02).window, 32u);
}

// Over a stretch of fixed duration the per-sample score differences of two
// states sum to a random walk of sqrt(samples) spread; the penalty keeps pace.
TEST(SampleDurations, TheSwitchPenaltyScalesWithTheRootOfTheRate) {
  SegmentationSettings s;
  s.switch_penalty = 50.0;
  EXPECT_FALSE(needs_sample_period(s));
  EXPECT_EQ(at_sample_period(s, 0.001).switch_penalty, 50.0);  // no rate given: as it is
  s.switch_penalty_rate = 50.0;
  EXPECT_TRUE(needs_sample_period(s));
  EXPECT_NEAR(at_sample_period(s, 1.0 / 50.0).switch_penalty, 50.0, 1e-12);
  EXPECT_NEAR(at_sample_period(s, 1.0 / 200.0).switch_penalty, 100.0, 1e-12);
  EXPECT_NEAR(at_sample_period(s, 1.0 / 1000.0).switch_penalty, 50.0 * std::sqrt(20.0), 1e-12);
  EXPECT_NE(describe_durations(at_sample_period(s, 0.005), 0.005).find("switch penalty 100"),
            std::string::npos);
}

TEST(SampleDurations, CountsInSamplesAreLeftAlone) {
  SegmentationSettings s;
  s.window = 40;
  s.min_segment_samples = 7;
  const SegmentationSettings out = at_sample_period(s, 0.001);
  EXPECT_EQ(out.window, 40u);
  EXPECT_EQ(out.min_segment_samples, 7u);
}

TEST(SampleDurations, InputsOfDifferentRatesAreRefusedByName) {
  const std::vector<Trajectory> same = {sampled("a.csv", 0.02, 100), sampled("b.csv", 0.0201, 90)};
  EXPECT_NEAR(common_sample_period(same), 0.02, 1e-12);
  const std::vector<Trajectory> mixed = {sampled("a.csv", 0.02, 100), sampled("b.csv", 0.001, 100)};
  try {
    common_sample_period(mixed);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "b.csv");
    EXPECT_NE(e.reason().find("but a.csv every 0.02 s"), std::string::npos) << e.reason();
  }
  try {
    common_sample_period({sampled("c.csv", 0.02, 1)});
    FAIL() << "no InputError for a single sample";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "c.csv");
    EXPECT_NE(e.reason().find("too few samples to tell the sampling rate"), std::string::npos)
        << e.what();
  }
}

TEST(SampleDurations, AWindowOfAFewMillisecondsIsWarnedAbout) {
  SegmentationSettings s;  // 30 samples
  const auto at1k = short_window_warning(s, sampled("fast.csv", 0.001, 100));
  ASSERT_TRUE(at1k.has_value());
  EXPECT_NE(at1k->find("fast.csv: the segmentation window of 30 samples spans 0.03 s"),
            std::string::npos)
      << *at1k;
  EXPECT_NE(at1k->find("window_seconds"), std::string::npos) << *at1k;
  EXPECT_FALSE(short_window_warning(s, sampled("paper.csv", 0.02, 100)).has_value());
  s.window_seconds = 0.6;
  EXPECT_FALSE(short_window_warning(at_sample_period(s, 0.001), sampled("fast.csv", 0.001, 100))
                   .has_value());
}

}  // namespace
}  // namespace contactid
