// SPDX-License-Identifier: MIT
// Output folders (engine/io/output_dir.hpp): an earlier run's outputs are not overwritten
// without --force; every filesystem failure is one line and exit 2, with nothing left
// half-written; a run that fails on the way says so in summary.json.
#include "engine/app/exit_codes.hpp"
#include "tests/support.hpp"
#include <algorithm>
#include <doctest/doctest.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

using namespace elbow;
namespace fs = std::filesystem;

namespace {
const std::string impact = test::source_path("scenes/wall_impact.toml");

// One line on stderr (the error), exit 2.
void check_one_line_error(const test::CliResult& r, const std::string& expected) {
  CAPTURE(r.output);
  CHECK(r.exit_code == exit_bad_input);
  CHECK(r.output.find(expected) != std::string::npos);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
}
} // namespace

TEST_CASE("--out naming an existing file is refused, and the file is left alone") {
  const std::string file = test::write_temp_file("not_a_folder", "precious\n");
  const auto r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}'", impact, file));
  check_one_line_error(r, fmt::format("--out {}: exists and is not a folder", file));
  CHECK(test::read_file(file) == "precious\n");
}

TEST_CASE("--out where no folder can be created (under /proc) is refused") {
  const auto r = test::run_elbow(fmt::format("run '{}' --quiet --out /proc/elbow_out/run", impact));
  check_one_line_error(r, "--out /proc/elbow_out/run: cannot create the folder");
}

TEST_CASE("an earlier run's folder is not overwritten unless --force") {
  const std::string out = test::temp_dir("force") + "/run";
  auto r = test::run_elbow(
      fmt::format("run '{}' --quiet --out '{}' --set scene.duration=1e-5", impact, out));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  const std::string before = test::read_file(out + "/summary.json");
  r = test::run_elbow(
      fmt::format("run '{}' --quiet --out '{}' --set scene.duration=2e-5", impact, out));
  check_one_line_error(r, "the folder already holds files (an earlier run?); use --force");
  CHECK(test::read_file(out + "/summary.json") == before);
  r = test::run_elbow(
      fmt::format("run '{}' --quiet --force --out '{}' --set scene.duration=2e-5", impact, out));
  CHECK_MESSAGE(r.exit_code == 0, r.output);
  CHECK(nlohmann::json::parse(test::read_file(out + "/summary.json"))["ticks"] == 200);
  // An empty existing folder is fine without --force.
  const std::string empty = test::temp_dir("empty_out");
  r = test::run_elbow(
      fmt::format("run '{}' --quiet --out '{}' --set scene.duration=1e-5", impact, empty));
  CHECK_MESSAGE(r.exit_code == 0, r.output);
}

TEST_CASE("--force removes the earlier run's outputs first: no stale gas snapshot is left") {
  // Six gas snapshots, then a shorter run with three into the same folder: the three beyond
  // its last would be left from the earlier run, as if they were the new run's. A file the
  // earlier run did not write (a user's note) stays.
  const std::string scene = test::source_path("tests/scenes/uniform_stream.toml");
  const std::string out = test::temp_dir("force_stale") + "/run";
  auto r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}' --set scene.duration=0.005 "
                                       "--set output.snapshot_interval=0.001",
                                       scene, out));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  REQUIRE(fs::exists(out + "/gas_00005.h5"));
  std::ofstream(out + "/notes.txt") << "mine\n";
  r = test::run_elbow(fmt::format("run '{}' --quiet --force --out '{}' --set scene.duration=0.002 "
                                  "--set output.snapshot_interval=0.001",
                                  scene, out));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  CHECK(fs::exists(out + "/gas_00002.h5"));
  CHECK_FALSE(fs::exists(out + "/gas_00003.h5"));
  CHECK_FALSE(fs::exists(out + "/gas_00005.h5"));
  CHECK(test::read_file(out + "/notes.txt") == "mine\n");
  // What is left is what the new summary lists, and the note.
  const auto listed = nlohmann::json::parse(test::read_file(out + "/summary.json"))["files"];
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& f : fs::directory_iterator(out))
    ++files;
  CHECK(files == listed.size() + 1);
}

TEST_CASE(
    "a snapshot file that cannot be written fails the run in one line, and the summary says why") {
  // A folder squatting on the snapshot file's temporary name: HDF5 cannot create it.
  const std::string out = test::temp_dir("unwritable");
  fs::create_directories(out + "/particles.h5.part");
  const auto r = test::run_elbow(fmt::format("run '{}' --quiet --force --out '{}'", impact, out));
  check_one_line_error(r, "particles.h5.part: cannot create the snapshot file");
  const auto s = nlohmann::json::parse(test::read_file(out + "/summary.json"));
  CHECK(s["status"] == "failed");
  CHECK(s["failure"].get<std::string>().find("cannot create the snapshot file") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(out + "/particles.h5"));
}

TEST_CASE("a summary that cannot be written is one line and exit 2, never a crash") {
  const std::string out = test::temp_dir("nosummary");
  fs::create_directories(out + "/summary.json.part");
  const auto r = test::run_elbow(
      fmt::format("run '{}' --quiet --force --out '{}' --set scene.duration=1e-5", impact, out));
  check_one_line_error(r, "summary.json: cannot write");
  CHECK_FALSE(fs::exists(out + "/summary.json"));
}

namespace {
// `elbow ARGS` with every file it writes limited to `kib` KiB (RLIMIT_FSIZE, SIGXFSZ
// ignored): a write past the limit fails with EFBIG, as on a full disk (ENOSPC) — the
// same failed write(2) for HDF5 and the streams, without mounting a small filesystem.
test::CliResult run_with_file_limit(int kib, const std::string& args) {
  return test::run_shell(
      fmt::format("bash -c \"trap '' XFSZ; ulimit -f {}; exec '{}' {}\"", kib, ELBOW_BINARY, args));
}

// What a run that ran out of room leaves: one line, exit 2 (once: ~100 lines of
// HDF5-DIAG, then a segmentation fault in HDF5's exit handler, exit 139), no
// diagnostics, a summary that says why, no unfinished file.
void check_out_of_room(const test::CliResult& r, const std::string& out,
                       const std::string& expected, const std::string& unfinished) {
  check_one_line_error(r, expected);
  CHECK(r.output.find("HDF5-DIAG") == std::string::npos);
  const auto s = nlohmann::json::parse(test::read_file(out + "/summary.json"));
  CHECK(s["status"] == "failed");
  CHECK(s["failure"].get<std::string>().find(expected) != std::string::npos);
  CHECK_FALSE(fs::exists(out + "/" + unfinished));
  CHECK_FALSE(fs::exists(out + "/" + unfinished + ".part"));
  for (const auto& e : fs::directory_iterator(out)) {
    CAPTURE(e.path().string());
    CHECK(e.path().string().find(".part") == std::string::npos);
  }
}
} // namespace

TEST_CASE("a disk that fills up during the run: one line, exit 2, the summary says so") {
  // The dry H-V bend writes 460 KB of snapshots in 0.3 s: the sixth does not fit in 300 KiB.
  const std::string out = test::temp_dir("fullsnap");
  const auto r = run_with_file_limit(
      300, fmt::format("run '{}' --quiet --force --out '{}' --set scene.duration=0.3",
                       test::source_path("scenes/hv_bend_dry.toml"), out));
  check_out_of_room(r, out, "particles.h5: cannot write snapshot /snapshots/", "particles.h5");
}

TEST_CASE("a gas output that does not fit: one line, exit 2, no half-written gas file") {
  // The H-V gas grid file is 2.4 MB: it cannot be written under a 1 MiB limit.
  const std::string out = test::temp_dir("fullgas");
  const auto r = run_with_file_limit(
      1024, fmt::format("run '{}' --quiet --force --out '{}' --set scene.duration=0.002",
                        test::source_path("scenes/hv_bend_gas.toml"), out));
  check_out_of_room(r, out, "gas_grid.h5: cannot write /", "gas_grid.h5");
}
