// SPDX-License-Identifier: MIT
#include "engine/app/study_command.hpp"
#include "engine/app/cli_support.hpp"
#include "engine/app/exit_codes.hpp"
#include "engine/app/studies.hpp"
#include "engine/core/input_error.hpp"
#include "engine/io/data_files.hpp"
#include <algorithm>
#include <fmt/format.h>

namespace elbow {

namespace {

// A study's own scene, shipped with the binary (engine/io/data_files.hpp).
std::string shipped_scene(const char* name) {
  try {
    return data_file(std::string("scenes/") + name);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
}

int run_overlap(StudyCommand& c) {
  OverlapStudyOptions o;
  o.scene = c.scene.empty() ? shipped_scene("wall_impact.toml") : c.scene;
  o.out_dir = c.out_dir.empty() ? "out/study_overlap" : c.out_dir;
  o.speeds = c.speeds.empty() ? std::vector<double>{1, 4, 7} : c.speeds;
  if (c.shear_moduli.empty()) // 1e3 .. 1e9 Pa, 1-2-5 per decade
    for (double decade = 1e3; decade < 2e9; decade *= 10)
      for (double m : {1.0, 2.0, 5.0})
        if (decade * m <= 1e9 * 1.0001) c.shear_moduli.push_back(decade * m);
  o.shear_moduli = c.shear_moduli;
  const auto cases = run_overlap_study(o);
  fmt::print("Max normal overlap / particle diameter (Du et al. 2015, Fig. 1)\n{}",
             overlap_table(cases));
  fmt::print("paper: < 2 % for G > 5e6 Pa at 1 m/s; ~25 % at G = 1e4 Pa (1 m/s); passes through "
             "below 1e4 (1 m/s), 5e4 (4 m/s), 1e5 Pa (7 m/s)\n");
  fmt::print("wrote {0}/overlap.csv and {0}/overlap.png\n", o.out_dir);
  return exit_ok;
}

int run_timestep(StudyCommand& c) {
  TimestepStudyOptions o;
  o.scene = c.scene.empty() ? shipped_scene("energy_test.toml") : c.scene;
  o.out_dir = c.out_dir.empty() ? "out/study_timestep" : c.out_dir;
  o.shear_moduli = c.shear_moduli.empty() ? std::vector<double>{1e9, 1e7} : c.shear_moduli;
  o.fractions = c.fractions.empty() ? std::vector<double>{0.1, 0.2, 0.4, 0.6, 0.8, 0.9,
                                                          1.0, 1.1, 1.2, 1.4, 1.6, 2.0}
                                    : c.fractions;
  std::sort(o.fractions.begin(), o.fractions.end());
  o.collisions = c.collisions;
  const auto result = run_timestep_study(o);
  fmt::print(
      "Energy-conservation test, {} collisions, v0 = 7 m/s, e = 1 (Du et al. 2015, Fig. 3)\n{}",
      o.collisions, timestep_table(result, o));
  fmt::print("wrote {0}/timestep.csv and {0}/timestep.png\n", o.out_dir);
  return exit_ok;
}

} // namespace

void add_study_command(CLI::App& elbow, StudyCommand& c, int& threads) {
  c.app = elbow.add_subcommand("study", "Run a Section 3 study of the paper");
  c.app->require_subcommand(1);
  c.overlap = c.app->add_subcommand("overlap", "Max overlap against shear modulus (Fig. 1)");
  c.overlap->add_option("--scene", c.scene, "Scene")->default_str("the shipped wall_impact.toml");
  c.overlap
      ->add_option("--shear-modulus", c.shear_moduli,
                   "Shear moduli G [Pa] (default 1e3..1e9, 1-2-5 per decade)")
      ->check(positive_finite());
  c.overlap->add_option("--speed", c.speeds, "Impact speeds [m/s] (default 1 4 7)")
      ->check(positive_finite());
  c.overlap->add_option("--out", c.out_dir, "Output directory (default out/study_overlap)");
  c.overlap->add_option("--threads", threads, "Worker threads")->check(CLI::Range(1, 1024));
  c.timestep = c.app->add_subcommand("timestep", "Energy-conservation test (Fig. 3)");
  c.timestep->add_option("--scene", c.scene, "Scene")->default_str("the shipped energy_test.toml");
  c.timestep->add_option("--shear-modulus", c.shear_moduli, "Shear moduli G [Pa] (default 1e9 1e7)")
      ->check(positive_finite());
  c.timestep->add_option("--fraction", c.fractions, "Fractions C of dt = C sqrt(m/k_n)")
      ->check(positive_finite());
  c.timestep->add_option("--collisions", c.collisions, "Collisions per case")
      ->check(CLI::Range(1, 100000));
  c.timestep->add_option("--out", c.out_dir, "Output directory (default out/study_timestep)");
  c.timestep->add_option("--threads", threads, "Worker threads")->check(CLI::Range(1, 1024));
}

int run_study_command(StudyCommand& c) {
  return *c.overlap ? run_overlap(c) : run_timestep(c);
}

} // namespace elbow
