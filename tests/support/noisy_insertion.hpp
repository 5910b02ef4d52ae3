// The simulator's default noisy insertion, the noise level the segmentation
// and estimation tests are held to (issue 3: 0.05 mm and 0.05 deg per axis).
#pragma once

#include <cstdint>

#include "contactid/sim/simulate.hpp"

namespace contactid::test {

inline sim::SimConfig noisy_insertion(std::uint64_t seed, int insertions = 1, double rate = 50.0) {
  sim::SimConfig c;
  c.position_noise = 5e-5;
  c.orientation_noise = 0.05 * sim::kDeg;
  c.seed = seed;
  c.insertions = insertions;
  c.rate = rate;
  return c;
}

}  // namespace contactid::test
