// Settings validation and the truth JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "contactid/errors.hpp"
#include "contactid/sim/simulate.hpp"

namespace contactid::sim {
namespace {

TEST(SimConfigCheck, DefaultsAreValid) { EXPECT_TRUE(config_errors(SimConfig{}).empty()); }

struct BadCase {
  const char* field;
  std::function<void(SimConfig&)> spoil;
};

TEST(SimConfigCheck, EachBadValueIsNamed) {
  const BadCase cases[] = {
      {"hole_radius", [](SimConfig& c) { c.hole_radius = c.peg_radius; }},
      {"hole_radius", [](SimConfig& c) { c.hole_radius = 0.004; }},
      {"rate", [](SimConfig& c) { c.rate = 0.0; }},
      {"rate", [](SimConfig& c) { c.rate = 10001.0; }},
      {"position_noise", [](SimConfig& c) { c.position_noise = -1e-4; }},
      {"orientation_noise", [](SimConfig& c) { c.orientation_noise = -1e-4; }},
      {"peg_length", [](SimConfig& c) { c.peg_length = std::numeric_limits<double>::quiet_NaN(); }},
      {"peg_radius", [](SimConfig& c) { c.peg_radius = -0.005; }},
      {"insertions", [](SimConfig& c) { c.insertions = 0; }},
      {"c1_duration", [](SimConfig& c) { c.c1_duration = 0.0; }},
      {"c2_duration", [](SimConfig& c) { c.c2_duration = 0.01; }},  // < 1 / 50 Hz
      {"free_between_duration", [](SimConfig& c) { c.free_between_duration = -1.0; }},
      {"tilt", [](SimConfig& c) { c.rocking_amplitude = 20.0 * kDeg; }},
      {"tilt", [](SimConfig& c) { c.tilt = 88.0 * kDeg; }},
      {"end_tilt", [](SimConfig& c) { c.end_tilt = 13.0 * kDeg; }},
      {"end_tilt", [](SimConfig& c) { c.end_tilt = 0.0; }},
      {"rocking_cycles", [](SimConfig& c) { c.rocking_cycles = -1; }},
  };
  for (const auto& bad : cases) {
    SimConfig c;
    bad.spoil(c);
    const auto errors = config_errors(c);
    ASSERT_FALSE(errors.empty()) << bad.field;
    EXPECT_EQ(errors.front().rfind(std::string(bad.field) + ":", 0), 0u)
        << bad.field << " -> " << errors.front();
  }
}

// The table both the check and the JSON read: every entry a distinct member,
// named when it is not finite, and written to the JSON with its value.
TEST(SimConfigCheck, EveryRealSettingIsCheckedAndWrittenUnderItsName) {
  const auto settings = real_settings();
  ASSERT_GE(settings.size(), 40u);
  for (std::size_t i = 0; i < settings.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_NE(std::string(settings[i].name), settings[j].name);
      EXPECT_NE(settings[i].member, settings[j].member) << settings[i].name;
    }
    SimConfig c;
    c.*settings[i].member = std::numeric_limits<double>::infinity();
    const auto errors = config_errors(c);
    ASSERT_FALSE(errors.empty()) << settings[i].name;
    EXPECT_EQ(errors.front(), std::string(settings[i].name) + ": inf must be a finite number");

    SimConfig marked;
    marked.*settings[i].member = 1234.5 + static_cast<double>(i);
    EXPECT_EQ(config_to_json(marked).at(settings[i].name).get<double>(),
              1234.5 + static_cast<double>(i));
  }
}

TEST(SimConfigCheck, AllViolationsAreReportedAtOnceAndSimulateThrows) {
  SimConfig c;
  c.rate = -1.0;
  c.position_noise = -1.0;
  c.hole_radius = 0.001;
  EXPECT_EQ(config_errors(c).size(), 3u);
  try {
    simulate(c);
    FAIL() << "simulate accepted an invalid config";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rate"), std::string::npos) << what;
    EXPECT_NE(what.find("position_noise"), std::string::npos) << what;
    EXPECT_NE(what.find("hole_radius"), std::string::npos) << what;
  }
}

TEST(SimTruthJson, HoldsParametersSegmentsRimPointsAndSettings) {
  SimConfig c;
  c.insertions = 2;
  c.position_noise = 2e-5;
  c.orientation_noise = 3e-4;
  c.seed = 99;
  const SimResult r = simulate(c);
  const nlohmann::json j = truth_to_json(r);
  EXPECT_EQ(j.at("parameters").size(), 6u);
  EXPECT_EQ(j.at("parameters").at("peg_radius").get<double>(), c.peg_radius);
  EXPECT_EQ(j.at("parameters").at("peg_length").get<double>(), c.peg_length);
  EXPECT_EQ(j.at("parameters").at("surface_height").get<double>(), c.surface_height);
  EXPECT_EQ(j.at("parameters").at("hole_center_x").get<double>(), c.hole_center_x);
  EXPECT_EQ(j.at("parameters").at("hole_center_y").get<double>(), c.hole_center_y);
  EXPECT_EQ(j.at("parameters").at("hole_radius").get<double>(), c.hole_radius);

  ASSERT_EQ(j.at("segments").size(), r.truth.segments.size());
  const auto& s1 = j.at("segments").at(1);
  EXPECT_EQ(s1.at("state"), "c1");
  EXPECT_EQ(s1.at("insertion"), 0);
  EXPECT_EQ(s1.at("first_index"), r.truth.segments[1].first_index);
  EXPECT_EQ(s1.at("last_index"), r.truth.segments[1].last_index);
  EXPECT_DOUBLE_EQ(s1.at("t_begin").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s1.at("t_end").get<double>(), 4.0);

  ASSERT_EQ(j.at("rim_points").size(), 4u);
  for (const auto& p : j.at("rim_points")) {
    const double dx = p.at("point").at(0).get<double>() - c.hole_center_x;
    const double dy = p.at("point").at(1).get<double>() - c.hole_center_y;
    EXPECT_NEAR(std::hypot(dx, dy), c.hole_radius, 1e-15);
    EXPECT_TRUE(p.at("state") == "c2" || p.at("state") == "c3");
  }
  EXPECT_EQ(j.at("rim_points").at(3).at("insertion"), 1);

  EXPECT_EQ(j.at("noise").at("position_std").get<double>(), 2e-5);
  EXPECT_EQ(j.at("noise").at("orientation_std").get<double>(), 3e-4);
  EXPECT_EQ(j.at("seed").get<std::uint64_t>(), 99u);
  EXPECT_EQ(j.at("sample_count").get<std::size_t>(), r.trajectory.size());
  EXPECT_EQ(j.at("config").at("spin_rate").get<double>(), 0.0);
  EXPECT_EQ(j.at("config").at("insertions").get<int>(), 2);
  EXPECT_EQ(j.at("config").at("c23_start_tilt").get<double>(), c.c23_start_tilt);
  EXPECT_EQ(j.at("effective").at("c23_start_tilt").get<double>(), effective_c23_start_tilt(c));
}

}  // namespace
}  // namespace contactid::sim
