// SPDX-License-Identifier: MIT
// What summary.json's stability section warns about and notes, computed apart from the
// JSON (docs/outputs.md, "The summary"). A warning is a fault of the run, said with what to
// change; a note is what a setting costs, said once.
#pragma once
#include "engine/core/world.hpp"
#include "engine/scene/timestep_check.hpp"
#include <string>
#include <vector>

namespace elbow {

struct RunNotes {
  std::vector<std::string> warnings, notes;
};

// The DEM's: the inlet short of its mass flux, particles through the wall, overlaps above
// dem.overlap_warning, energy growth in a closed elastic scene, the time-step verdict; the
// notes of the time-step check and of the gas CFL check.
RunNotes dem_run_notes(const World& world, const TimestepReport& timestep,
                       const GasCflReport& gas_cfl);
// The gas's: a CFL above the accuracy limit, outlet flow off the inlet's.
void add_gas_warnings(const GasMonitor& monitor, std::vector<std::string>& warnings);

} // namespace elbow
