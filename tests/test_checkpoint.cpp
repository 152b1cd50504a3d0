// SPDX-License-Identifier: MIT
// Checkpoint and restart (engine/io/checkpoint.hpp): a continued run is bitwise identical to an
// uninterrupted one; SIGINT stops cleanly with a restart file; a killed write leaves the old
// file readable; damaged or mismatched files are refused with exit 2.
#include "engine/app/exit_codes.hpp"
#include "engine/io/hdf5_archive.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "engine/run/restart.hpp"
#include "engine/run/simulation.hpp"
#include "tests/support.hpp"
#include <algorithm>
#include <chrono>
#include <csignal>
#include <doctest/doctest.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <hdf5.h>
#include <nlohmann/json.hpp>
#include <thread>

using namespace elbow;
namespace fs = std::filesystem;

namespace {

// The H-V test pipe with an inlet (random insertion, pair and wall contacts with history,
// reordering every 200 steps) and a probe on the outlet leg (accumulated statistics).
std::string inlet_scene_with_probe(const std::string& dir) {
  const std::string path = dir + "/pipe_inlet_probe.toml";
  std::ofstream(path) << test::read_file(test::source_path("tests/scenes/pipe_inlet.toml"))
                      << "\n[[probe]]\nstation = 1.0\nbins = 8\nmap_bins = 4\n";
  return path;
}

nlohmann::json summary(const std::string& dir) {
  return nlohmann::json::parse(test::read_file(dir + "/summary.json"));
}

// Every snapshot of two runs holds the same bits (HDF5 layouts may differ; data may not).
void check_same_snapshots(const std::string& a, const std::string& b) {
  const SnapshotData last = read_snapshot(a, -1);
  std::size_t count = 0;
  for (long s = 0;; ++s) {
    SnapshotData x, y;
    try {
      x = read_snapshot(a, s);
    } catch (const InputError&) {
      break;
    }
    REQUIRE_NOTHROW(y = read_snapshot(b, s));
    CAPTURE(s);
    CHECK(x.time == y.time);
    CHECK(x.id == y.id);
    CHECK(x.position == y.position);
    CHECK(x.velocity == y.velocity);
    CHECK(x.angular_velocity == y.angular_velocity);
    CHECK(x.radius == y.radius);
    ++count;
  }
  CHECK(count >= 3);
  CHECK_THROWS_AS(read_snapshot(b, long(count)), InputError); // no extra snapshots either
  CHECK(read_snapshot(b, -1).time == last.time);
}

void check_same_results(const nlohmann::json& a, const nlohmann::json& b) {
  CHECK(a["ticks"] == b["ticks"]);
  CHECK(a["time_steps"] == b["time_steps"]);
  CHECK(a["simulated_time"] == b["simulated_time"]);
  CHECK(a["particles"] == b["particles"]);
  CHECK(a["stability"] == b["stability"]);
  CHECK(a["metrics"] == b["metrics"]);
  CHECK(a["probes"] == b["probes"]);
}

// All values of a dataset of doubles (any shape).
std::vector<double> read_dataset(const std::string& path, const char* name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t space = H5Dget_space(d);
  std::vector<double> v(std::size_t(H5Sget_simple_extent_npoints(space)));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

bool wait_for(const std::string& path, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (fs::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

} // namespace

TEST_CASE("restart: a run stopped at a checkpoint and continued is bitwise identical") {
  // 0.06 s of the inlet pipe (~1,400 particles at the end): the first run stops at 0.0335 s,
  // between snapshots (every 0.01 s), mid-way through the inlet's insertion and the
  // probe's window; the restart continues it to 0.06 s. Every snapshot, the particle
  // counts, the stability record and the probe statistics must match exactly.
  const std::string dir = test::temp_dir("restart");
  const std::string scene = inlet_scene_with_probe(dir);
  const std::string set = "--set output.snapshot_interval=0.01 --set dem.reorder_interval=200";
  auto r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}/full' {}", scene, dir, set));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  r = test::run_elbow(fmt::format(
      "run '{}' --quiet --out '{}/part' {} --set scene.duration=0.0335 --checkpoint-every 0.005",
      scene, dir, set));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  const CheckpointHeader h = read_checkpoint_header(dir + "/part/checkpoint.h5");
  CHECK(h.ticks == 6700);
  CHECK(h.format_version == checkpoint_format_version);
  // The restart takes the scene from the file and continues into the same folder.
  r = test::run_elbow(fmt::format("run --restart '{}/part/checkpoint.h5' --quiet {} "
                                  "--set scene.duration=0.06",
                                  dir, set));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  const auto full = summary(dir + "/full"), cont = summary(dir + "/part");
  CHECK(full["probes"][0]["crossings"].get<int>() > 0); // the probe statistics are exercised
  CHECK(full["particles"]["final"].get<int>() > 1000);
  check_same_results(full, cont);
  check_same_snapshots(dir + "/full/particles.h5", dir + "/part/particles.h5");
  CHECK(test::read_file(dir + "/full/particles.xdmf") ==
        test::read_file(dir + "/part/particles.xdmf"));
  REQUIRE(fs::exists(dir + "/full/probe_map_sD1.csv"));
  CHECK(test::read_file(dir + "/full/probe_map_sD1.csv") ==
        test::read_file(dir + "/part/probe_map_sD1.csv"));
  CHECK(test::read_file(dir + "/full/probes.csv") == test::read_file(dir + "/part/probes.csv"));
  CHECK_FALSE(fs::exists(dir + "/part/particles.continued.h5"));
}

TEST_CASE("restart: in the middle of a wall collision, the impact monitor carries on") {
  // The wall-impact scene: contact starts at 1e-4 s and lasts ~1e-4 s; stopping at 1.5e-4 s
  // cuts through it, so the contact's tangential history, the monitor's open collision and
  // the force buffers of the last step must all survive for the metrics to match.
  const std::string dir = test::temp_dir("restart_impact");
  const std::string scene = test::source_path("scenes/wall_impact.toml");
  auto r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}/full'", scene, dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  r = test::run_elbow(fmt::format(
      "run '{}' --quiet --out '{}/part' --set scene.duration=1.5e-4 --checkpoint-every 1e-4", scene,
      dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  CHECK(summary(dir + "/part")["metrics"]["collisions"] == 1); // stopped inside the contact
  r = test::run_elbow(fmt::format("run --restart '{0}/part/checkpoint.h5' --quiet --out '{0}/cont' "
                                  "--set scene.duration=2e-3",
                                  dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  const auto full = summary(dir + "/full"), cont = summary(dir + "/cont");
  CHECK(full["metrics"]["first_collision"]["restitution"].is_number());
  check_same_results(full, cont);
  // A restart into another folder carries the snapshots over from the checkpoint's folder.
  CHECK(read_snapshot(dir + "/cont/particles.h5", 0).time == 0.0);
  CHECK(read_snapshot(dir + "/cont/particles.h5", -1).position ==
        read_snapshot(dir + "/full/particles.h5", -1).position);
}

TEST_CASE("SIGINT: the run stops between ticks with a checkpoint, then restarts to the same end") {
  // A real SIGINT to a child `elbow run` once its first checkpoint exists. It must exit with
  // exit_interrupted, leave summary.json "interrupted" at the time reached, a complete
  // particles.h5 and a restart file at that time; the restart must then end exactly where
  // an uninterrupted run ends.
  const std::string dir = test::temp_dir("sigint");
  const std::string scene = test::source_path("tests/scenes/pipe_inlet.toml");
  const std::vector<std::string> set{"--set", "inlet.mass_flux=30",
                                     "--set", "scene.duration=0.4",
                                     "--set", "output.snapshot_interval=0.05"};
  std::vector<std::string> args{
      "run", scene, "--quiet", "--out", dir + "/run", "--checkpoint-every", "0.002"};
  args.insert(args.end(), set.begin(), set.end());
  const int pid = test::spawn_elbow(args, dir + "/log.txt");
  REQUIRE(pid > 0);
  REQUIRE(wait_for(dir + "/run/checkpoint.h5", 120));
  kill(pid, SIGINT);
  const int rc = test::wait_exit(pid);
  const std::string log = test::read_file(dir + "/log.txt");
  CAPTURE(log);
  REQUIRE(rc == exit_interrupted);
  CHECK(log.find("interrupted at t = ") != std::string::npos);
  CHECK(log.find("elbow run --restart") != std::string::npos);
  const auto s = summary(dir + "/run");
  CHECK(s["status"] == "interrupted");
  const double reached = s["simulated_time"].get<double>();
  CHECK(reached > 0.0);
  CHECK(reached < 0.4);
  const CheckpointHeader h = read_checkpoint_header(dir + "/run/checkpoint.h5");
  CHECK(h.time == reached); // the checkpoint is the state at the stop
  CHECK_FALSE(fs::exists(dir + "/run/particles.h5.part"));
  CHECK(read_snapshot(dir + "/run/particles.h5", 0).time == 0.0);

  auto r = test::run_elbow(fmt::format("run --restart '{}/run/checkpoint.h5' --quiet", dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}/full' {}", scene, dir,
                                  "--set inlet.mass_flux=30 --set scene.duration=0.4 "
                                  "--set output.snapshot_interval=0.05"));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  CHECK(summary(dir + "/run")["status"] == "completed");
  check_same_results(summary(dir + "/full"), summary(dir + "/run"));
  check_same_snapshots(dir + "/full/particles.h5", dir + "/run/particles.h5");
}

TEST_CASE("a write killed at any moment leaves the previous checkpoint readable") {
  // SIGKILL a run that writes a checkpoint every 10 steps, at spread-out moments; whatever
  // the moment, checkpoint.h5 (if one exists yet) must be a complete, loadable restart file.
  // A kill that lands inside a write leaves checkpoint.h5.part beside it.
  const std::string dir = test::temp_dir("killed");
  const std::string scene = test::source_path("tests/scenes/pipe_inlet.toml");
  const Params params = test::scene("tests/scenes/pipe_inlet.toml");
  int loaded = 0, inside_write = 0;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const std::string out = fmt::format("{}/k{}", dir, attempt);
    const int pid = test::spawn_elbow(
        {"run", scene, "--quiet", "--out", out, "--checkpoint-every", "5e-5"}, dir + "/log.txt");
    REQUIRE(pid > 0);
    REQUIRE(wait_for(out + "/checkpoint.h5", 120));
    std::this_thread::sleep_for(std::chrono::milliseconds(37 * attempt + 5));
    kill(pid, SIGKILL);
    CHECK(test::wait_exit(pid) == 128 + SIGKILL);
    inside_write += fs::exists(out + "/checkpoint.h5.part");
    Simulation sim(params);
    CHECK_NOTHROW(read_checkpoint(sim, params, out + "/checkpoint.h5"));
    loaded += sim.ticks_done() > 0;
  }
  CHECK(loaded == 8);
  MESSAGE(fmt::format("{} of 8 kills landed inside a checkpoint write", inside_write));
  // A stale .part of a killed write is simply overwritten by the next write.
  const std::string out = dir + "/k0";
  auto r = test::run_elbow(fmt::format("run --restart '{0}/checkpoint.h5' --quiet --set "
                                       "scene.duration=0.01 --checkpoint-every 0.001",
                                       out));
  CAPTURE(r.output);
  CHECK(r.exit_code == 0);
  CHECK_FALSE(fs::exists(out + "/checkpoint.h5.part"));
  CHECK(read_checkpoint_header(out + "/checkpoint.h5").ticks == 2000);
}

namespace {
// Rewrites one value of a dataset or a scalar attribute in place, as silent corruption of
// the file's data would.
void poke_dataset(const std::string& file, const char* dataset, double value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  const hsize_t start[1] = {0}, count[1] = {1};
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t mem = H5Screate_simple(1, count, nullptr);
  H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, &value);
  H5Sclose(mem), H5Sclose(space), H5Dclose(d), H5Fclose(f);
}
void poke_version(const std::string& file, std::int64_t version) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT64, &version);
  H5Aclose(a), H5Fclose(f);
}
// Adds `line` to the recorded scene of a restart file (and its hash): a file written
// before some key was declared restart-safe records that key; this makes one.
void add_recorded_key(const std::string& file, const std::string& line) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  std::string config;
  REQUIRE(read_attr(f, "restart_config", config));
  config += line + "\n";
  H5Adelete(f, "restart_config");
  H5Adelete(f, "scene_hash");
  write_attr(f, "restart_config", config);
  write_attr(f, "scene_hash", text_hash(config));
  H5Fclose(f);
}
} // namespace

TEST_CASE("a damaged, foreign or mismatched restart file is refused with exit 2") {
  // Each case: the command exits 2 with one line naming the file (or the key) and what is
  // wrong, and writes nothing.
  const std::string dir = test::temp_dir("corrupt");
  const std::string scene = test::source_path("scenes/wall_impact.toml");
  auto r = test::run_elbow(fmt::format(
      "run '{}' --quiet --out '{}/run' --set scene.duration=2e-4 --checkpoint-every 1e-4", scene,
      dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  const std::string good = dir + "/run/checkpoint.h5";
  const std::string bytes = test::read_file(good);
  REQUIRE(bytes.size() > 1000);
  auto variant = [&](const std::string& name, const std::string& content) {
    const std::string path = dir + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  };
  auto refused = [&](const std::string& file, const std::string& expected,
                     const std::string& extra = "") {
    const std::string out = dir + "/out_" + fs::path(file).filename().string();
    const auto res = test::run_elbow(
        fmt::format("run '{}' --restart '{}' --quiet --out '{}' {}", scene, file, out, extra));
    CAPTURE(file);
    CAPTURE(res.output);
    CHECK(res.exit_code == exit_bad_input);
    CHECK(res.output.find(expected) != std::string::npos);
    CHECK(std::count(res.output.begin(), res.output.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
  };
  refused(dir + "/missing.h5", "missing.h5: no such restart file");
  refused(variant("empty.h5", ""), "empty.h5: not an HDF5 file");
  refused(variant("text.h5", "[scene]\nduration = 1\n"), "text.h5: not an HDF5 file");
  refused(variant("truncated.h5", bytes.substr(0, bytes.size() / 2)), "truncated.h5: ");
  refused(variant("tail_cut.h5", bytes.substr(0, bytes.size() - 64)), "tail_cut.h5: ");
  // Silent corruption of the data: HDF5 reads it fine, the content hash does not match.
  const std::string flipped = variant("flipped.h5", bytes);
  poke_dataset(flipped, "/ParticleState/position.z", 0.123);
  refused(flipped, "flipped.h5: content hash mismatch");
  const std::string old = variant("version.h5", bytes);
  poke_version(old, 99);
  refused(old, fmt::format("version.h5: restart format version 99 is not the {} this Elbow reads",
                           checkpoint_format_version));
  // A snapshot file is an HDF5 file but not a restart file.
  refused(dir + "/run/particles.h5", "particles.h5: not an Elbow restart file");
  // The physics may not change on restart: the key and the --set that changed it are named.
  refused(good,
          "--set material.particle.friction=0.5: material.particle.friction: 0.5 here, 0.29999",
          "--set material.particle.friction=0.5");
  // Another scene altogether: its first differing key is named at its line.
  const std::string other = test::source_path("scenes/energy_test.toml");
  const auto res = test::run_elbow(
      fmt::format("run '{}' --restart '{}' --quiet --out '{}/o'", other, good, dir));
  CHECK(res.exit_code == exit_bad_input);
  CHECK(res.output.find("in the restart file") != std::string::npos);
  // A file written before a key was declared restart-safe records it: that key is ignored,
  // any other key the scene does not set is refused.
  const std::string older = variant("older.h5", bytes);
  add_recorded_key(older, "dem.skin_ratio = 1.0");
  r = test::run_elbow(fmt::format("run '{}' --restart '{}' --quiet --out '{}/older' "
                                  "--set scene.duration=3e-4",
                                  scene, older, dir));
  CHECK_MESSAGE(r.exit_code == 0, r.output);
  const std::string foreign = variant("foreign_key.h5", bytes);
  add_recorded_key(foreign, "wall[7].point = [0.0, 0.0, 0.0]");
  refused(foreign, "the restart file sets wall[7].point = [0.0, 0.0, 0.0], the scene does not");
  // Keys declared restart-safe may change.
  r = test::run_elbow(
      fmt::format("run --restart '{}' --quiet --out '{}/ok' --set scene.duration=3e-4 "
                  "--set output.snapshot_interval=1e-4",
                  good, dir));
  CHECK_MESSAGE(r.exit_code == 0, r.output);
}

TEST_CASE("restart with gas: the gas fields, the coupling and the particles carry on bitwise") {
  // The inlet pipe coupled to a gas phase (11.9 m/s, gas dt 5e-4 s: 100 DEM steps per gas
  // step), 20 ms in one go against 10 ms, a checkpoint, and 10 ms more; in the simplified
  // model without overlap and in the traditional one with the gas step overlapped (whose next
  // gas step takes the last closed interval's S, B and eps_g from the file). The particles,
  // the summary's gas and coupling sections (pressure-drop history, flux extremes, limiter
  // counts, loss breakdown, exchange history, steady-state checks) and every gas snapshot
  // (including eps_g and S) must match bit for bit.
  for (const std::string config : {"simplified false", "traditional true"}) {
    CAPTURE(config);
    const std::string model = config.substr(0, config.find(' '));
    const std::string overlap = config.substr(config.find(' ') + 1);
    const std::string dir = test::temp_dir("restart_gas_" + model);
    const std::string scene = test::source_path("tests/scenes/pipe_inlet.toml");
    const std::string set = "--set gas.model=" + model + " --set coupling.overlap=" + overlap +
                            " --set gas.inlet_velocity=11.9 --set gas.dt=5e-4 "
                            "--set output.snapshot_interval=0.005";
    auto r = test::run_elbow(fmt::format(
        "run '{}' --quiet --out '{}/full' {} --set scene.duration=0.02", scene, dir, set));
    REQUIRE_MESSAGE(r.exit_code == 0, r.output);
    r = test::run_elbow(fmt::format(
        "run '{}' --quiet --out '{}/part' {} --set scene.duration=0.01 --checkpoint-every 0.005",
        scene, dir, set));
    REQUIRE_MESSAGE(r.exit_code == 0, r.output);
    CHECK(read_checkpoint_header(dir + "/part/checkpoint.h5").ticks == 20); // gas steps
    r = test::run_elbow(fmt::format(
        "run --restart '{}/part/checkpoint.h5' --quiet {} --set scene.duration=0.02", dir, set));
    REQUIRE_MESSAGE(r.exit_code == 0, r.output);
    const auto full = summary(dir + "/full"), cont = summary(dir + "/part");
    check_same_results(full, cont);
    CHECK(full["gas"]["steps"] == 40);
    CHECK(full["gas"] == cont["gas"]);
    CHECK(full["coupling"] == cont["coupling"]);
    CHECK(full["coupling"]["model"] == model);
    check_same_snapshots(dir + "/full/particles.h5", dir + "/part/particles.h5");
    for (int k = 0; k <= 4; ++k) {
      const std::string name = fmt::format("/gas_{:05d}.h5", k);
      CAPTURE(name);
      REQUIRE(fs::exists(dir + "/part" + name));
      for (const char* field : {"velocity", "pressure", "nu_t", "u_tau", "eps_g", "S", "time"}) {
        CAPTURE(field);
        CHECK(read_dataset(dir + "/full" + name, field) ==
              read_dataset(dir + "/part" + name, field));
      }
    }
    CHECK(test::read_file(dir + "/full/gas.xdmf") == test::read_file(dir + "/part/gas.xdmf"));
  }
}

namespace {
// The times of a particle snapshot file's snapshots, in order.
std::vector<double> particle_snapshot_times(const std::string& file) {
  std::vector<double> times;
  for (long s = 0;; ++s) {
    try {
      times.push_back(read_snapshot(file, s).time);
    } catch (const InputError&) {
      break;
    }
  }
  return times;
}
} // namespace

TEST_CASE(
    "restart after a run that ended off the snapshot interval: one series, as uninterrupted") {
  // 0.01 s with snapshots every 0.004 s ends with one at 0.01 (the end), off the interval.
  // Continued to 0.02 s, both series must read as the uninterrupted run's: 0, 0.004, ...,
  // 0.02 (the gas series once kept the 0.01 snapshot, the particle series did not). Then a
  // restart of a checkpoint already at the end is refused before it touches the folder
  // (it once "completed", rewriting the summary and cutting the series short).
  const std::string dir = test::temp_dir("restart_offgrid");
  const std::string scene = test::source_path("tests/scenes/pipe_inlet.toml");
  const std::string set =
      "--set gas.model=simplified --set gas.inlet_velocity=11.9 --set gas.dt=5e-4 "
      "--set output.snapshot_interval=0.004";
  auto r = test::run_elbow(fmt::format(
      "run '{}' --quiet --out '{}/full' {} --set scene.duration=0.02", scene, dir, set));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  r = test::run_elbow(fmt::format(
      "run '{}' --quiet --out '{}/part' {} --set scene.duration=0.01 --checkpoint-every 0.01",
      scene, dir, set));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  // The checkpoint is at the end of its run: nothing to continue.
  const std::string summary_before = test::read_file(dir + "/part/summary.json");
  r = test::run_elbow(fmt::format("run --restart '{}/part/checkpoint.h5'", dir));
  CAPTURE(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("checkpoint.h5: the run it holds is at t = 0.01 s, already at the end "
                      "(scene.duration = 0.01 s): nothing to continue; extend it with --set "
                      "scene.duration=T") != std::string::npos);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  CHECK(test::read_file(dir + "/part/summary.json") == summary_before);
  // The series is probed file by file: without its last file (0.01 s) the probe meets a
  // missing one, which once printed a 14-line HDF5-DIAG block on a successful restart.
  fs::remove(dir + "/part/gas_00003.h5");
  r = test::run_elbow(fmt::format(
      "run --restart '{}/part/checkpoint.h5' --quiet {} --set scene.duration=0.02", dir, set));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  CHECK(r.output.find("HDF5") == std::string::npos);
  const std::vector<double> times = particle_snapshot_times(dir + "/part/particles.h5");
  CHECK(times == particle_snapshot_times(dir + "/full/particles.h5"));
  REQUIRE(times.size() == 6); // 0, 0.004, 0.008, 0.012, 0.016, 0.02
  CHECK(test::read_file(dir + "/full/gas.xdmf") == test::read_file(dir + "/part/gas.xdmf"));
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::string name = fmt::format("/gas_{:05d}.h5", k);
    CAPTURE(name);
    CHECK(read_dataset(dir + "/part" + name, "time") == std::vector<double>{times[k]});
  }
}

TEST_CASE("restart: a k-epsilon gas run continued is bitwise identical") {
  // k and epsilon are state (components/gas_fields.hpp): the restart file must carry them.
  // The H-V gas bend under k-epsilon, 0.1 s straight through against 0.05 s + a restart to
  // 0.1 s: the last gas snapshot (velocity, pressure, nu_t, k, epsilon) must match exactly.
  const std::string dir = test::temp_dir("restart_k_epsilon");
  const std::string scene = test::source_path("scenes/hv_bend_gas.toml");
  const std::string set =
      "--set 'gas.turbulence=\"k_epsilon\"' --set output.snapshot_interval=0.05 --quiet";
  auto r = test::run_elbow(
      fmt::format("run '{}' {} --out '{}/full' --set scene.duration=0.1", scene, set, dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  r = test::run_elbow(
      fmt::format("run '{}' {} --out '{}/part' --set scene.duration=0.05 --checkpoint-every 0.05",
                  scene, set, dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  r = test::run_elbow(
      fmt::format("run --restart '{}/part/checkpoint.h5' --quiet --set scene.duration=0.1", dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  REQUIRE(fs::exists(dir + "/part/gas_00002.h5"));
  for (const char* field : {"velocity", "pressure", "nu_t", "k", "epsilon"}) {
    CAPTURE(field);
    const std::vector<double> a = read_dataset(dir + "/full/gas_00002.h5", field);
    CHECK(!a.empty());
    CHECK(a == read_dataset(dir + "/part/gas_00002.h5", field));
  }
}
