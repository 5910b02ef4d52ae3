#include "contactid/app/tilt_search_output.hpp"

#include <cmath>
#include <numbers>
#include <ostream>
#include <string>

namespace contactid::app {

namespace {

// JSON has no infinity or NaN: a cell whose pipeline failed has neither.
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

// The refinement's names of the angles, in TiltCell::angles' order.
constexpr const char* kAngleNames[] = {"grasp_tilt_x", "grasp_tilt_y", "environment_tilt_x",
                                       "environment_tilt_y"};

}  // namespace

nlohmann::json tilt_search_json(const TiltSearchResult& search) {
  nlohmann::json cells = nlohmann::json::array();
  for (const TiltCell& c : search.cells)
    cells.push_back({{"angles", c.angles},
                     {"log_likelihood", finite_or_null(c.log_likelihood)},
                     {"misfit", finite_or_null(c.misfit)},
                     {"plausible", c.plausible},
                     {"failure", c.failure}});
  nlohmann::json j = {{"found", search.found},
                      {"note", search.note},
                      {"alternations", search.alternations},
                      {"environment_first", search.environment_first},
                      {"polish_rounds", search.polish_rounds},
                      {"polished_without_lift_off", search.polished_without_lift_off},
                      {"other_cells_polished", search.other_cells_polished},
                      {"from_other_cell", search.from_other_cell},
                      {"cells", cells}};
  if (search.found) {
    for (std::size_t k = 0; k < search.angles.size(); ++k) j[kAngleNames[k]] = search.angles[k];
    j["pivot"] = {search.pivot.x(), search.pivot.y(), search.pivot.z()};
    j["start_cell"] = search.start_cell;
    j["refinement_fits"] = search.refinement_fits;
  }
  return j;
}

void print_tilt_search(std::ostream& out, const TiltSearchResult& search) {
  constexpr double kDegrees = 180.0 / std::numbers::pi;
  out << "tilt search (" << search.cells.size() << " cells): ";
  if (search.found)
    out << "start at grasp (" << search.angles[0] * kDegrees << ", " << search.angles[1] * kDegrees
        << ") deg, environment (" << search.angles[2] * kDegrees << ", "
        << search.angles[3] * kDegrees << ") deg after "
        << (search.environment_first
                ? "the environment's grid first (the grasp's first led to nothing that fits), "
                : "")
        << (search.alternations > 0
                ? std::to_string(search.alternations) + " round(s) of searching each again, "
                : std::string())
        << search.polish_rounds << " round(s) of refining and segmenting again"
        << (search.polished_without_lift_off ? " (segmented without the lift-off)" : "")
        << (search.from_other_cell ? ", from a plausible cell other than the grids' best" : "")
        << (search.refinement_fits ? "" : "; " + search.note)
        << "; the two-pass estimates and rim points below are in the tilted axes\n";
  else
    out << "nothing found (" << search.note << "); the rigid pipeline's start is used\n";
}

}  // namespace contactid::app
