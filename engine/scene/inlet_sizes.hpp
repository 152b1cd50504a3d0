// SPDX-License-Identifier: MIT
// The inlet's size distribution from the scene's inlet keys (docs/dem.md, "Size
// distributions"); the keys' rules (engine/scene/scene_rules.cpp) have passed.
#pragma once
#include "components/size_distribution.hpp"
#include "engine/scene/scene_params.hpp"

namespace elbow {

// Rosin-Rammler's default truncation: 1 % of the mass finer than d_min, 1 % coarser than d_max.
inline constexpr double rosin_rammler_default_tail = 0.01;

SizeDistribution inlet_size_distribution(const InletSection& inlet);

} // namespace elbow
