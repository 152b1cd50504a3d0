// SPDX-License-Identifier: MIT
// The conveying limits of a coupled run (docs/outputs.md, "Conveying limits"): from the
// particles each piece of the pipe holds over the window (LineHoldup), whether the line
// conveys (dilute), or a horizontal leg grows a settled layer (saltation), a rising leg fills
// with gas below the particles' terminal velocity (choking), or the pipe fills without bound
// (blockage); each found with its figures and a warning that says what to change.
#pragma once
#include "engine/core/world.hpp"
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace elbow {

// The summary's `conveying` section ({"flow_regime": ..., pieces, terminal velocity, ...});
// null without a coupled pipe with an inlet. Appends a warning per limit found.
nlohmann::json conveying_json(const World& w, double window_start,
                              std::vector<std::string>& warnings);

} // namespace elbow
