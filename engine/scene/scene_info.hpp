// SPDX-License-Identifier: MIT
// What a scene is, as the stages, the run loop and the outputs need it (docs/design.md,
// "Layers"): which phases and contacts it has, how long it runs, how fast its particles may
// hit a wall.
#pragma once
#include "components/gas_settings.hpp"
#include <cstdint>
#include <string>
#include <string_view>

namespace elbow {

struct SceneInfo {
  std::string file, name;
  double duration = 1.0;
  double snapshot_interval = 0;
  double impact_speed = 0;   // largest expected impact speed (check)
  std::string impact_source; // where impact_speed comes from
  bool pair_contacts = false;
  bool wall_contacts = false;
  bool monitor = false;
  bool inlet = false;
  bool dem = false;                          // particles or an inlet: DEM stages are built
  bool gas = false;                          // gas.model != "none": a gas stage is built
  GasModel gas_model = GasModel::simplified; // with gas only
  std::uint64_t dem_steps_per_gas_step = 0;  // with gas and DEM only
};

// The run's model as summary.json and `elbow graph` name it: "dem" for a scene without gas,
// else the gas model ("traditional" or "simplified").
inline std::string_view model_name(const SceneInfo& info) {
  if (!info.gas) return "dem";
  return info.gas_model == GasModel::traditional ? "traditional" : "simplified";
}

} // namespace elbow
