// JSON has no NaN or Inf: a value that is not finite is written as null.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace contactid::app {

inline nlohmann::json json_number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace contactid::app
