// SPDX-License-Identifier: MIT
// probe[].t_start = "auto" (docs/outputs.md, "Probes"): the window opens once the line is
// steady by the stated criterion, and a run too short to become steady says so.
#include "engine/run/run_loop.hpp"
#include "engine/run/simulation.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>

using namespace elbow;

namespace {

// The short H-V pipe (0.15 m leg, bend up, 0.15 m rising leg), no gas, pellets fed at
// 31.1 kg/(m^2 s) and 7 m/s: they cross it in ~0.06 s, so the line is steady well before the
// watch's 0.2 s span has passed; a probe 1 D after the bend with the automatic window.
Params auto_scene(double duration) {
  std::string text = test::read_file(test::source_path("tests/scenes/pipe_inlet.toml"));
  text += "\n[[probe]]\nstation = 1.0\nt_start = \"auto\"\n";
  return Params::load(test::write_temp_file("auto_probe.toml", text),
                      {"inlet.mass_flux=31.1", fmt::format("scene.duration={}", duration)});
}

RunResult run_quietly(Simulation& sim) {
  RunOptions options;
  options.progress = false;
  options.plots = false;
  options.out_dir = test::temp_dir("probe_auto") + "/out"; // the probes' digest is written there
  return run(sim, options);
}

} // namespace

TEST_CASE("t_start = \"auto\": the window opens at the first watch where the line is steady") {
  Simulation sim(auto_scene(0.5));
  const RunResult r = run_quietly(sim);
  REQUIRE(r.completed);
  const ProbeWatch& watch = sim.world().get<ProbeSet>().watch;
  const Probe& probe = sim.world().get<ProbeSet>().probes.front();
  // not before the inlet has run a whole span (0.2 s), and well before the end: a line this
  // short is steady soon after (the particles in the pipe settle within 5 % by ~0.33 s)
  CHECK(watch.opened_at >= 0.2);
  CHECK(watch.opened_at < 0.45);
  CHECK(probe.t_start == watch.opened_at);
  // the criterion held at that watch: the outlet let out what the inlet put in, within 5 %,
  // over the span before it
  const std::size_t now = watch.time.size() - 1;
  std::size_t then = 0;
  while (watch.time[then] < watch.opened_at - watch.span - 1e-12)
    ++then;
  REQUIRE(watch.time[now] == watch.opened_at);
  const double in = watch.inserted[now] - watch.inserted[then];
  const double out = watch.removed_outlet[now] - watch.removed_outlet[then];
  CHECK(std::abs(out / in - 1.0) <= 0.05);
  // the probe sampled from then on only, and the summary says when it opened
  CHECK(probe.crossings > 0);
  const auto& digest = r.summary["probes"][0];
  CHECK(digest["window_opened_at"].get<double>() == watch.opened_at);
  CHECK(digest["window"][0].get<double>() == watch.opened_at);
}

TEST_CASE("t_start = \"auto\": a run shorter than the watch's span never opens it, and says so") {
  Simulation sim(auto_scene(0.15));
  const RunResult r = run_quietly(sim);
  REQUIRE(r.completed);
  const auto& digest = r.summary["probes"][0];
  CHECK(digest["window_opened_at"].is_null());
  CHECK(digest["window"][0].is_null());
  CHECK(digest["crossings"] == 0);
  bool warned = false;
  for (const auto& w : r.summary["stability"]["warnings"])
    warned = warned ||
             w.get<std::string>().find("its automatic window never opened") != std::string::npos;
  CHECK(warned);
}
