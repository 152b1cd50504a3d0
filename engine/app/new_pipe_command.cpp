// SPDX-License-Identifier: MIT
#include "engine/app/new_pipe_command.hpp"
#include "engine/app/cli_support.hpp"
#include "engine/app/exit_codes.hpp"
#include "engine/run/simulation.hpp"
#include "engine/scene/params.hpp"
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

namespace elbow {

void add_new_pipe_command(CLI::App& new_cmd, NewPipeCommand& c) {
  auto* new_pipe = new_cmd.add_subcommand(
      "pipe", "A scene for your own pipe: diameter, then legs and bends in order");
  c.app = new_pipe;
  NewPipeOptions& np = c.options;
  new_pipe->add_option("--diameter", np.diameter, "Pipe diameter D [m]")
      ->required()
      ->check(positive_finite());
  new_pipe->add_option("--inlet-axis", np.inlet_axis,
                       "Flow direction at the inlet: +x (default), -x, +y, -y, up, down");
  new_pipe->add_option("--leg", c.legs, "A straight leg of this length [m]")->take_all();
  new_pipe
      ->add_option(
          "--bend", c.bends,
          "A bend: DIRECTION[:RADIUS[:ANGLE]], DIRECTION up, down, left, right (seen from above, "
          "looking downstream), +x .. -z; RADIUS of the centreline [m] (default D), ANGLE [deg] "
          "(default 90)")
      ->take_all();
  new_pipe->add_option("--mass-flux", np.mass_flux,
                       "Solids mass flux G_s [kg/(m^2 s)] (default 30)");
  new_pipe
      ->add_option("--particle-radius", np.particle_radius, "Particle radius [m] (default 0.0015)")
      ->check(positive_finite());
  new_pipe
      ->add_option("--particle-velocity", np.particle_velocity,
                   "Particle speed at the inlet, along its axis [m/s] (default 7)")
      ->check(CLI::NonNegativeNumber);
  new_pipe
      ->add_option("--gas", np.gas,
                   "Gas model: none (default), simplified, traditional (with the shipped "
                   "bends' tuning: developed inlet profile, overlap, refresh every 25 DEM "
                   "steps, the inlet opened after one gas flush)")
      ->check(CLI::IsMember({"none", "simplified", "traditional"}));
  new_pipe->add_option("--gas-velocity", np.gas_velocity,
                       "Bulk gas velocity at the inlet [m/s] (default 15)");
  new_pipe
      ->add_option("--probe", np.probes, "A probe this many diameters after the last bend's exit")
      ->take_all();
  new_pipe
      ->add_option("--probe-start", np.probe_start,
                   "Start of the probes' averaging window [s] (default: 0 dry, a third "
                   "of the run with gas)")
      ->check(CLI::NonNegativeNumber);
  new_pipe->add_option("--duration", np.duration, "Simulated time [s] (default 1)")
      ->check(positive_finite());
  new_pipe->add_option("--name", np.name, "scene.name (default: the file's stem)");
  new_pipe->add_option("--out", c.out, "Scene file to write")->required();
  new_pipe->add_flag("--force", c.force, "Replace an existing file");
}

int run_new_pipe_command(NewPipeCommand& c, const std::string& command_line) {
  NewPipeOptions& np = c.options;
  // The pieces in the order typed: CLI11 keeps the order of options as parsed.
  std::size_t leg = 0, bend = 0;
  for (const CLI::Option* o : c.app->parse_order()) {
    if (o->get_name() == "--leg") np.pieces.push_back({"--leg", c.legs.at(leg++)});
    if (o->get_name() == "--bend") np.pieces.push_back({"--bend", c.bends.at(bend++)});
  }
  np.command_line = command_line;
  if (np.name.empty()) np.name = std::filesystem::path(c.out).stem().string();
  const std::string text = new_pipe_scene(np);
  if (std::filesystem::exists(c.out) && !c.force)
    throw InputError(
        fmt::format("--out {}: the file exists; choose another name or add --force", c.out));
  const std::string part = c.out + ".part";
  {
    std::ofstream f(part);
    f << text;
    if (!f.good()) throw InputError(fmt::format("--out {}: cannot write {}", c.out, part));
  }
  try { // the scene written must load: checked before it takes its name, and messages
        // name that name (with the line in the text it would have had)
    Simulation check(Params::load(part, {"dem.allow_unstable=true"}, c.out));
  } catch (const InputError& e) {
    std::filesystem::remove(part);
    throw InputError(fmt::format("{} (not written)", e.what()));
  } catch (...) {
    std::filesystem::remove(part);
    throw;
  }
  std::filesystem::rename(part, c.out);
  fmt::print("wrote {}: {} pieces; next: elbow check {} && elbow run {}\n", c.out, np.pieces.size(),
             c.out, c.out);
  return exit_ok;
}

} // namespace elbow
