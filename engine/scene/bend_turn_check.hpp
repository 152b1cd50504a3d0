// SPDX-License-Identifier: MIT
// A bend's `turn` must be perpendicular to the pipe axis arriving at the bend. Checked on
// the scene before the pipe is built, so that the error names the turn's own line and gives
// the perpendicular vector nearest to what was typed.
#pragma once
#include "components/pipe_geometry.hpp"
#include "engine/scene/params.hpp"
#include <vector>

namespace elbow {

// Throws InputError at geometry.segment[k].turn for the first bend whose turn is not
// perpendicular (|cos| > kPerpendicularTolerance) to its incoming axis.
void check_bend_turns(const Params& p, const std::vector<PipeSegmentSpec>& pieces);

} // namespace elbow
