// SPDX-License-Identifier: MIT
// Helpers shared by the tests: scene paths, temporary directories, running the CLI.
#pragma once
#include "components/fluid_grid.hpp"
#include "components/gas_settings.hpp"
#include "components/pipe_geometry.hpp"
#include "engine/scene/params.hpp"
#include <string>
#include <vector>

namespace elbow::test {

inline std::string source_path(const std::string& relative) {
  return std::string(ELBOW_SOURCE_DIR) + "/" + relative;
}

// A straight pipe along +x from the origin.
inline PipeSystem straight_pipe(double diameter, double length) {
  PipeSegmentSpec s;
  s.kind = PipeSegmentSpec::Kind::straight;
  s.length = length;
  return build_pipe(diameter, Vec3(0, 0, 0), Vec3(1, 0, 0), {s}, 0);
}

// The bend tests' gas: the paper's 11.9 m/s from a developed inlet, the other settings the
// defaults (mixing length, 5 mm cells, 5e-4 s).
inline GasSolverSettings developed_inlet_gas() {
  GasSolverSettings s;
  s.inlet_velocity = 11.9;
  s.inlet_profile = InletProfile::developed;
  return s;
}

// The 1/7 power law of a developed pipe flow of bulk velocity U in a pipe of radius R along x
// through the origin, on the x-faces of the grid: the start of the developed-pipe tests.
void set_power_law_profile(const FluidGrid& grid, Vec3Array& u, double U, double R);

inline Params scene(const std::string& relative, const std::vector<std::string>& overrides = {}) {
  return Params::load(source_path(relative), overrides);
}

// A fresh, empty directory under the system temp dir.
std::string temp_dir(const std::string& tag);

// Writes `text` into a file in a fresh temp dir and returns its path.
std::string write_temp_file(const std::string& name, const std::string& text);

struct CliResult {
  int exit_code = -1;
  std::string output; // stdout and stderr together
};
// Runs a shell command line, its stdout and stderr together.
CliResult run_shell(const std::string& command);
// Runs the elbow binary with the given argument string (shell syntax); with a timeout, a
// run that takes longer is killed (exit code 137).
CliResult run_elbow(const std::string& args, double timeout_s = 0);

std::string read_file(const std::string& path);

// Starts the elbow binary with these arguments (no shell), its output into `log`; returns
// the child's pid (for sending it a signal). wait_exit() returns its exit code, or
// 128 + the signal that killed it.
int spawn_elbow(const std::vector<std::string>& args, const std::string& log);
int wait_exit(int pid);

} // namespace elbow::test
