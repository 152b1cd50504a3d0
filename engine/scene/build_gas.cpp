// SPDX-License-Identifier: MIT
// The scene builder's gas sections: the gas phase on the pipe's cut-cell grid, and its
// coupling to the particles (docs/coupling.md).
#include "engine/core/gas_stage.hpp"
#include "engine/scene/scene_sections.hpp"
#include <cmath>

namespace elbow {

void build_gas(const Params& p, const SceneParams& sp, World& world, SceneInfo& info,
               GasCflReport& cfl) {
  const GasSection& gas = sp.gas;
  const std::string& model = gas.model;
  info.gas = model != "none";
  if (!info.gas) return;
  info.gas_model = model == "traditional" ? GasModel::traditional : GasModel::simplified;
  GasSolverSettings& s = world.get<GasSolverSettings>();
  s.model = info.gas_model;
  s.density = gas.density;
  s.viscosity = gas.viscosity;
  s.inlet_velocity = gas.inlet_velocity;
  s.dt = gas.dt;
  s.cell_size = gas.cell_size;
  s.turbulence = *turbulence_model_from_string(gas.turbulence); // a checked choice key
  s.inlet_turbulence_intensity = gas.inlet_turbulence_intensity;
  s.inlet_length_scale = gas.inlet_length_scale;
  s.inlet_profile =
      gas.inlet_profile == "developed" ? InletProfile::developed : InletProfile::uniform;
  s.tolerance = gas.tolerance;
  s.max_iterations = int(gas.max_iterations);
  s.gravity = sp.scene.gravity;
  cfl = check_gas_cfl(s.inlet_velocity, s.dt, s.cell_size, s.max_substep_cfl);
  const PipeSystem& pipe = *world.get<Walls>().pipe; // scene rule gas_needs_pipe
  try {
    init_gas_world(world, pipe, s, FluidGridOptions{});
  } catch (const std::invalid_argument& e) {
    p.fail("gas.model", e.what());
  }
  set_gas_pressure_stations(world, pipe);
}

void build_coupling(const SceneParams& sp, World& world, SceneInfo& info, WorkTeam& team) {
  if (!info.gas || !info.dem) return;
  const GasSolverSettings& gas = world.get<GasSolverSettings>();
  // a whole multiple (scene rule gas_dt_multiple)
  info.dem_steps_per_gas_step = std::uint64_t(std::llround(gas.dt / world.get<DemSettings>().dt));
  CouplingSettings& c = world.get<CouplingSettings>();
  c.enabled = true;
  c.model = gas.model;
  const CouplingSection& keys = sp.coupling;
  c.drag_law = keys.drag_law == "di_felice" ? DragLaw::di_felice : DragLaw::schiller_naumann;
  c.gas = GasProperties{gas.density, gas.viscosity};
  c.eps_floor = keys.eps_floor;
  c.refresh_steps = std::uint64_t(keys.refresh_steps); // divides (rule)
  c.substeps = info.dem_steps_per_gas_step;
  c.serial_below = std::size_t(keys.serial_below);
  c.overlap = keys.overlap;
  if (c.overlap) c.team = &team;
  // the conveying-limit record (docs/outputs.md, "Conveying limits"): every 10 gas steps; a
  // particle resting on the wall is slower than a fifth of the superficial gas velocity
  if (const auto& pipe = world.get<Walls>().pipe) {
    LineHoldup& holdup = world.get<LineHoldup>();
    holdup.segments = pipe->segments.size();
    holdup.every = 10;
    holdup.settled_speed = 0.2 * gas.inlet_velocity;
    // the piece of each fluid cell by the arc length of its centre (as the gas loss breakdown)
    const FluidGrid& grid = world.get<FluidGrid>();
    // and its downstream direction: the leg's axis, or the bend's centreline tangent there
    holdup.cell_piece.resize(grid.n_fluid);
    holdup.cell_direction.resize(grid.n_fluid);
    for (std::size_t c = 0; c < grid.n_fluid; ++c) {
      const double s = pipe_wall_query(*pipe, cell_centre(grid, c)).arc_length;
      const std::size_t k = segment_at(*pipe, s);
      const PipeSegment& g = pipe->segments[k];
      holdup.cell_piece[c] = std::int16_t(k);
      holdup.cell_direction[c] =
          g.kind == PipeSegmentSpec::Kind::straight ? g.axis_in : centreline_at(*pipe, s).tangent;
    }
  }
}

} // namespace elbow
