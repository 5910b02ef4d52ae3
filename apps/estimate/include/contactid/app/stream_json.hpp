// The JSON of the streaming mode: the prior read from an offline RESULT.json,
// and the per-sample and final lines (docs/streaming.md lists every key).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "contactid/pose.hpp"
#include "contactid/stream/stream_engine.hpp"

namespace contactid::app {

/// Holds every state's global parameters at the prior's values while
/// scoring, with the prior's std as their uncertainty: a state's own
/// solution in `states` where RESULT.json has one for that parameter (pass 2
/// made its values consistent with each other, as the offline loop uses
/// them), otherwise the `parameters` entry.
/// \throw InputError(path, 0, reason) when the file is unreadable, not JSON
///        or has no `parameters` object.
void apply_prior(const std::string& path, stream::StreamSetup& setup);

/// One sample's line: t, line, sample, state, posterior, parameters (and
/// warming_up / label when they apply).
nlohmann::json sample_line(const stream::StreamEngine& engine, const PoseSample& sample,
                           const std::string* label);

/// The last line: final, reason, samples, the state and posterior of the
/// last sample, parameters, every contact state's own estimate, the noise.
nlohmann::json final_line(const stream::StreamEngine& engine, const std::string& reason,
                          const PoseSample* last);

}  // namespace contactid::app
