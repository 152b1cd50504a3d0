// SPDX-License-Identifier: MIT
// The pressure drop per piece of the pipe, split the way a conveying line is sized
// (docs/outputs.md, "Pressure breakdown"): the gas's own part (wall friction, momentum and
// hydrostatic head, from the final gas fields) beside the solids' additional part (the force
// the particles take from the gas over the window: their weight in a rising leg, their
// acceleration and the wall's friction on them), and what neither explains (a bend's form
// loss). Built from the summary's gas loss breakdown and conveying record.
#pragma once
#include <nlohmann/json.hpp>

namespace elbow {

// `loss_breakdown`: the summary's gas.loss_breakdown (sections with *_along_flow_N);
// `conveying`: its conveying section (null in a gas-only run: no solids part); `area`: the
// pipe's cross-section, m^2. {"pieces": [...], "total": {...}}, or null without sections.
nlohmann::json pressure_breakdown_json(const nlohmann::json& loss_breakdown,
                                       const nlohmann::json& conveying, double area);

} // namespace elbow
