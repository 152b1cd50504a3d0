// SPDX-License-Identifier: MIT
// An install stands alone: `cmake --install` puts elbow with its scenes and plot scripts
// under a prefix, the installed binary carries no path into the source folder, and from an
// empty working folder it runs the time-step study and a shipped scene with their plots
// (engine/io/data_files.hpp finds the files relative to the binary).
#include "tests/support.hpp"
#include <doctest/doctest.h>
#include <filesystem>
#include <fmt/format.h>

using namespace elbow;
namespace fs = std::filesystem;

TEST_CASE("the installed binary runs a study and a scene from an empty folder, plots included") {
  const fs::path build = fs::path(ELBOW_BINARY).parent_path();
  const std::string prefix = test::temp_dir("install");
  const auto installed =
      test::run_shell(fmt::format("cmake --install '{}' --prefix '{}'", build.string(), prefix));
  REQUIRE_MESSAGE(installed.exit_code == 0, installed.output);
  const std::string elbow = prefix + "/bin/elbow";
  REQUIRE(fs::exists(elbow));
  CHECK(fs::exists(prefix + "/share/elbow/scenes/energy_test.toml"));
  CHECK(fs::exists(prefix + "/share/elbow/scenes/hv_bend.toml"));
  CHECK(fs::exists(prefix + "/share/elbow/scripts/plot_probes.py"));
  CHECK(fs::exists(prefix + "/share/elbow/scripts/plot_study.py"));
  // No path into the source folder is compiled in: moving or deleting the clone cannot
  // break the install. (Checked on the Release build: with assertions on, as in the
  // sanitizer build, their messages carry the source file names, which nothing opens.)
#ifdef NDEBUG
  CHECK(test::read_file(elbow).find(ELBOW_SOURCE_DIR) == std::string::npos);
#endif

  const std::string empty = test::temp_dir("install_cwd");
  const auto study = test::run_shell(fmt::format(
      "cd '{}' && '{}' study timestep --shear-modulus 1e7 --fraction 0.2 0.4 --collisions 20",
      empty, elbow));
  REQUIRE_MESSAGE(study.exit_code == 0, study.output);
  CHECK(fs::file_size(empty + "/out/study_timestep/timestep.csv") > 0);
  CHECK(fs::file_size(empty + "/out/study_timestep/timestep.png") > 1000);
  CHECK(study.output.find("not written") == std::string::npos);

  // A shipped dry bend, long enough for its probes' window (from 0.2 s) to open.
  const auto run = test::run_shell(
      fmt::format("cd '{}' && '{}' run '{}/share/elbow/scenes/hv_bend_dry.toml' --quiet "
                  "--set scene.duration=0.25 --set output.snapshot_interval=0.25",
                  empty, elbow, prefix));
  REQUIRE_MESSAGE(run.exit_code == 0, run.output);
  CHECK(fs::file_size(empty + "/out/hv_bend_dry/probes_distribution.png") > 1000);
  CHECK(run.output.find("not written") == std::string::npos);
}
