// SPDX-License-Identifier: MIT
// The task graph is derived from the systems' signatures and holds only what the
// scene needs.
#include "engine/run/simulation.hpp"
#include "tests/support.hpp"
#include <atomic>
#include <chrono>
#include <doctest/doctest.h>
#include <tbb/global_control.h>
#include <thread>

using namespace elbow;

namespace {
void write_a(ParticleState&) {}
void read_a_write_b(const ParticleState&, WallForces&) {}
void read_a_write_c(const ParticleState&, ContactForces&) {}
void read_bc_write_a(const WallForces&, const ContactForces&, ParticleState&) {}

std::vector<std::string> names(const Stage& s) {
  std::vector<std::string> out;
  for (const auto& n : s.nodes())
    out.push_back(n.name);
  return out;
}
} // namespace

TEST_CASE("dependencies follow reads and writes: two readers run concurrently") {
  std::vector<SystemNode> nodes = {system_node<&write_a>("a"), system_node<&read_a_write_b>("b"),
                                   system_node<&read_a_write_c>("c"),
                                   system_node<&read_bc_write_a>("d")};
  CHECK(nodes[1].access.size() == 2);
  CHECK_FALSE(nodes[1].access[0].write);
  CHECK(nodes[1].access[1].write);
  const auto deps = derive_dependencies(nodes);
  CHECK(deps[0].empty());
  CHECK(deps[1] == std::vector<std::size_t>{0});
  CHECK(deps[2] == std::vector<std::size_t>{0});    // b and c are independent
  CHECK(deps[3] == std::vector<std::size_t>{1, 2}); // a -> d is implied through b and c
}

TEST_CASE("a single-particle scene schedules no broadphase; two particles do") {
  Simulation one(test::scene("scenes/wall_impact.toml"));
  const auto n1 = names(one.step_stage());
  CHECK(std::find(n1.begin(), n1.end(), "broadphase") == n1.end());
  CHECK(std::find(n1.begin(), n1.end(), "wall_contact") != n1.end());
  Simulation two(test::scene("tests/scenes/two_spheres.toml"));
  const auto n2 = names(two.step_stage());
  CHECK(std::find(n2.begin(), n2.end(), "broadphase") != n2.end());
  CHECK(std::find(n2.begin(), n2.end(), "wall_contact") == n2.end()); // no walls
  CHECK(std::find(n2.begin(), n2.end(), "impact_monitor") == n2.end());
  Simulation off(test::scene("tests/scenes/two_spheres.toml", {"dem.pair_contacts=false"}));
  const auto n3 = names(off.step_stage());
  CHECK(std::find(n3.begin(), n3.end(), "broadphase") == n3.end());
}

TEST_CASE("the flow graph and the sequential order give identical results on a branching "
          "graph") {
  // The pipe with an inlet and a probe: after the drift its DEM step branches (probe
  // sampling, wall contacts, broadphase -> pair contacts) and joins at the second kick.
  const std::vector<std::string> set = {"inlet.mass_flux=40", "dem.serial_below=0",
                                        "dem.parallel_grain=64"};
  Simulation a(test::scene("tests/scenes/pipe_inlet.toml", set));
  Simulation b(test::scene("tests/scenes/pipe_inlet.toml", set));
  std::size_t joins = 0;
  for (const auto& d : a.step_stage().dependencies())
    joins += d.size() >= 2;
  REQUIRE(joins >= 1);
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    REQUIRE(a.advance(6000, StageOrder::graph));
  }
  REQUIRE(b.advance(6000));
  const auto& sa = a.world().get<ParticleState>();
  const auto& sb = b.world().get<ParticleState>();
  REQUIRE(sa.size() > 50);
  CHECK(sa.position.x == sb.position.x);
  CHECK(sa.velocity.y == sb.velocity.y);
  CHECK(sa.angular_velocity.z == sb.angular_velocity.z);
}

namespace {
// Two independent nodes that each wait for the other to start: they meet only if the flow
// graph runs them at the same time.
std::atomic<int> started{0};
std::atomic<int> met{0};
double wait_s = 0;
void meet() {
  started.fetch_add(1);
  const auto t0 = std::chrono::steady_clock::now();
  while (started.load() < 2 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < wait_s)
    std::this_thread::yield();
  if (started.load() == 2) met.fetch_add(1);
}
void meet_b(const ParticleState&, WallForces&) {
  meet();
}
void meet_c(const ParticleState&, ContactForces&) {
  meet();
}
} // namespace

TEST_CASE("the flow graph runs independent nodes concurrently; the ordered policy does not") {
  tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
  World world;
  Profiler profiler;
  Stage stage("branches");
  stage.add(system_node<&write_a>("a"));
  stage.add(system_node<&meet_b>("b"));
  stage.add(system_node<&meet_c>("c"));
  stage.add(system_node<&read_bc_write_a>("d"));
  stage.build(world, profiler);
  REQUIRE(stage.dependencies()[1] == stage.dependencies()[2]); // b and c: both after a only
  started = 0;
  met = 0;
  wait_s = 10.0; // the second thread has ten seconds to take the other branch
  stage.run();
  CHECK(met.load() == 2); // each saw the other running
  started = 0;
  met = 0;
  wait_s = 0.05;
  stage.run_sequential();
  CHECK(met.load() == 1); // b waited in vain; c found b done
}

TEST_CASE("the schedule's check: stages that share a written component may not overlap") {
  // overlap_conflict (engine/core/scheduler.hpp) is what lets the gas step run beside the
  // DEM sub-steps; it must name the component and both systems, whichever side writes.
  Stage gas("gas"), dem("dem"), other("other");
  gas.add(system_node<&read_a_write_b>("reads_state"));
  dem.add(system_node<&write_a>("writes_state"));
  other.add(system_node<&read_a_write_c>("also_reads_state"));
  const std::string why = overlap_conflict(gas, dem);
  CHECK(why == "ParticleState: written by dem/writes_state, read by gas/reads_state");
  CHECK(overlap_conflict(dem, gas) == why);
  CHECK(overlap_conflict(gas, other).empty()); // both only read ParticleState
  // The shipped coupled bend passes it (Simulation checks it when built, with overlap).
  Simulation sim(test::scene("scenes/hv_bend.toml", {"scene.duration=0.01"}));
  CHECK(sim.world().get<CouplingSettings>().overlap);
  CHECK(overlap_conflict(sim.gas_stage(), sim.step_stage()).empty());
  CHECK(overlap_conflict(sim.gas_stage(), sim.setup_stage()).empty());
}
