// SPDX-License-Identifier: MIT
// The pressure along the pipe (docs/outputs.md, "Pressure breakdown"): every gas run in a pipe
// writes the final field's cross-section mean against the centreline distance, the
// per-piece breakdown beside it, and a plot of both.
#pragma once
#include "components/fluid_grid.hpp"
#include "components/gas_fields.hpp"
#include "components/pipe_geometry.hpp"
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace elbow {

// The mean gas pressure (weighted by the cells' open volume) over bins along the centreline
// (a cell long, at least D/5), from the inlet face (s = 0) to the outlet face: bin centres s and
// means.
struct PressureProfile {
  std::vector<double> s, pressure; // m, Pa (empty bins left out)
};
PressureProfile pressure_along_pipe(const FluidGrid& grid, const PipeSystem& pipe,
                                    const GasPressure& pressure);

// The columns of a piece's row (the summary's pressure_breakdown.pieces, after "piece"): its
// place, then the pressures in Pa.
inline constexpr std::array<const char*, 11> pressure_breakdown_columns{
    "s_begin_m",
    "s_end_m",
    "pressure_drop_Pa",
    "gas_Pa",
    "gas_wall_friction_Pa",
    "gas_momentum_Pa",
    "gas_hydrostatic_Pa",
    "solids_Pa",
    "weight_support_Pa",
    "acceleration_and_wall_friction_Pa",
    "rest_Pa"};
inline constexpr std::size_t pressure_breakdown_first_pressure = 2;

// Writes DIR/pressure_along_pipe.csv (s_m,pressure_Pa), DIR/pressure_sections.csv (the
// summary's pressure_breakdown rows) and, with `plot`, DIR/pressure_along_pipe.png
// (scripts/plot_pressure.py); appends each file written to `files`.
void write_pressure_outputs(const PressureProfile& profile, const nlohmann::json& breakdown,
                            const std::string& dir, const std::string& title, bool plot,
                            std::vector<std::string>& files);

} // namespace elbow
