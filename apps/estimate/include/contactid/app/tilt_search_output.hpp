// The environment tilt search (contactid/refine/tilt_search.hpp) in
// RESULT.json ("tilt_search") and in the summary.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>

#include "contactid/refine/tilt_search.hpp"

namespace contactid::app {

/// {"found", "note", "alternations", "environment_first", "polish_rounds",
/// "polished_without_lift_off", "other_cells_polished", "from_other_cell", and with "found"
/// "grasp_tilt_x", "grasp_tilt_y", "environment_tilt_x", "environment_tilt_y" (rad), "pivot" [x,
/// y, z], "start_cell" (the four angles) and "refinement_fits"; "cells": [{"angles" (those four),
/// "log_likelihood", "misfit", "plausible", "failure"}]}; null for a number a failed cell has not.
nlohmann::json tilt_search_json(const TiltSearchResult& search);

/// One line: the start found (degrees) and the cells tried, or why none.
void print_tilt_search(std::ostream& out, const TiltSearchResult& search);

}  // namespace contactid::app
