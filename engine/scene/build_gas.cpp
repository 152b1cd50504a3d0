// SPDX-License-Identifier: MIT
// The scene builder's gas sections: the gas phase on the pipe's cut-cell grid, and its
// coupling to the particles (docs/coupling.md).
#include "engine/core/gas_stage.hpp"
#include "engine/scene/scene_sections.hpp"
#include <cmath>

namespace elbow {

void build_gas(const Params& p, World& world, SceneInfo& info, GasCflReport& cfl) {
  const std::string model = p.text("gas.model");
  info.gas = model != "none";
  if (!info.gas) return;
  info.gas_model = model == "traditional" ? GasModel::traditional : GasModel::simplified;
  GasSolverSettings& s = world.get<GasSolverSettings>();
  s.model = info.gas_model;
  s.density = p.real("gas.density");
  s.viscosity = p.real("gas.viscosity");
  s.inlet_velocity = p.real("gas.inlet_velocity");
  s.dt = p.real("gas.dt");
  s.cell_size = p.real("gas.cell_size");
  s.turbulence = p.text("gas.turbulence") == "laminar" ? TurbulenceModel::laminar
                                                       : TurbulenceModel::mixing_length;
  s.inlet_profile =
      p.text("gas.inlet_profile") == "developed" ? InletProfile::developed : InletProfile::uniform;
  s.tolerance = p.real("gas.tolerance");
  s.max_iterations = int(p.integer("gas.max_iterations"));
  s.gravity = p.vec3("scene.gravity");
  cfl = check_gas_cfl(s.inlet_velocity, s.dt, s.cell_size, s.max_substep_cfl);
  const PipeSystem& pipe = *world.get<Walls>().pipe; // scene rule gas_needs_pipe
  try {
    init_gas_world(world, pipe, s, FluidGridOptions{});
  } catch (const std::invalid_argument& e) {
    p.fail("gas.model", e.what());
  }
  set_gas_pressure_stations(world, pipe);
}

void build_coupling(const Params& p, World& world, SceneInfo& info, WorkTeam& team) {
  if (!info.gas || !info.dem) return;
  const GasSolverSettings& gas = world.get<GasSolverSettings>();
  // a whole multiple (scene rule gas_dt_multiple)
  info.dem_steps_per_gas_step = std::uint64_t(std::llround(gas.dt / world.get<DemSettings>().dt));
  CouplingSettings& c = world.get<CouplingSettings>();
  c.enabled = true;
  c.model = gas.model;
  c.drag_law =
      p.text("coupling.drag_law") == "di_felice" ? DragLaw::di_felice : DragLaw::schiller_naumann;
  c.gas = GasProperties{gas.density, gas.viscosity};
  c.eps_floor = p.real("coupling.eps_floor");
  c.refresh_steps = std::uint64_t(p.integer("coupling.refresh_steps")); // divides (rule)
  c.substeps = info.dem_steps_per_gas_step;
  c.serial_below = std::size_t(p.integer("coupling.serial_below"));
  c.overlap = p.boolean("coupling.overlap");
  if (c.overlap) c.team = &team;
}

} // namespace elbow
