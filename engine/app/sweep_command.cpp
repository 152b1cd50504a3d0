// SPDX-License-Identifier: MIT
#include "engine/app/sweep_command.hpp"
#include "engine/app/exit_codes.hpp"
#include "engine/app/sweep.hpp"
#include <algorithm>
#include <filesystem>
#include <thread>

namespace elbow {

void add_sweep_command(CLI::App& elbow, SweepCommand& c) {
  c.app = elbow.add_subcommand(
      "sweep", "Run a scene over the values of one or more keys (the state diagram of a line)");
  c.app->add_option("scene", c.scene, "Scene file (TOML)")->required()->check(CLI::ExistingFile);
  c.app
      ->add_option("--vary", c.vary,
                   "KEY=START:STOP:STEP or KEY=V1,V2,...; repeat for more keys (every "
                   "combination runs; the first key is the diagram's abscissa)")
      ->required();
  c.app->add_option("--set", c.set, "Override a scene key in every case: key=value");
  c.app->add_option("--jobs", c.jobs, "Cases run at the same time, each its own process")
      ->check(CLI::Range(1, 256));
  c.app->add_option("--threads", c.threads, "Worker threads per case (default: cores / jobs)")
      ->check(CLI::Range(1, 1024));
  c.app->add_option("--out", c.out_dir, "Sweep folder (default: out/sweep_<scene name>)");
  c.app->add_flag("--no-plot", c.no_plot, "Do not draw sweep.png");
}

int run_sweep_command(SweepCommand& c) {
  SweepOptions o;
  o.scene = c.scene;
  o.out_dir =
      c.out_dir.empty() ? "out/sweep_" + std::filesystem::path(c.scene).stem().string() : c.out_dir;
  o.binary = std::filesystem::read_symlink("/proc/self/exe").string();
  for (const auto& v : c.vary)
    o.axes.push_back(parse_sweep_axis(v));
  o.common = c.set;
  o.jobs = c.jobs;
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  o.threads = c.threads > 0 ? c.threads : std::max(1, cores / c.jobs);
  o.plot = !c.no_plot;
  const auto summary = run_sweep(o);
  int code = exit_ok;
  for (const auto& r : summary["cases"])
    if (r["exit_code"].get<int>() != 0 && code == exit_ok) code = r["exit_code"].get<int>();
  return code;
}

} // namespace elbow
