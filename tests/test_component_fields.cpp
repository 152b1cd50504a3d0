// SPDX-License-Identifier: MIT
// Each component's declared fields (components/fields.hpp) against what the restart file
// holds and restores. The registry refuses at compile time a component that does not say
// what a restart does with it (engine/core/world.hpp); these cases check that every
// evolving component and each of its declared fields is in a written restart file, and
// that a declared field comes back from it (the overlap record did not before format 5).
#include "engine/core/world.hpp"
#include "engine/run/restart.hpp"
#include "support.hpp"
#include <doctest/doctest.h>
#include <hdf5.h>
#include <set>
#include <string>
#include <vector>

using namespace elbow;

namespace {

template <class M>
struct record_list : std::false_type {};
template <class T>
struct record_list<std::vector<T>> : std::bool_constant<DeclaresFields<T>> {};

// The datasets a declared field is stored as (engine/io/hdf5_archive.hpp): vectors as
// name.x/.y/.z, a list of strings as name.bytes/.lengths, a list of records from its count,
// a nested struct by its own fields.
template <class M>
void datasets_of(const std::string& name, const M& member, std::vector<std::string>& out) {
  if constexpr (std::is_same_v<M, Vec3Array> || std::is_same_v<M, std::vector<Vec3>>) {
    for (const char* c : {".x", ".y", ".z"})
      out.push_back(name + c);
  } else if constexpr (std::is_same_v<M, std::vector<std::string>>) {
    out.push_back(name + ".bytes"), out.push_back(name + ".lengths");
  } else if constexpr (DeclaresFields<M>) {
    for_each_field(member, [&](std::string_view f, const auto& m) {
      datasets_of(name + "." + std::string(f), m, out);
    });
  } else if constexpr (record_list<M>::value) {
    out.push_back(name + ".count");
  } else {
    out.push_back(name);
  }
}

bool exists(hid_t file, const std::string& path) {
  return H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0;
}

} // namespace

TEST_CASE("every component has a name of its own and says what a restart does with it") {
  std::set<std::string_view> names(component_names.begin(), component_names.end());
  CHECK(names.size() == component_names.size());
  std::size_t state = 0;
  std::apply(
      [&](const auto&... c) {
        ((state += std::remove_cvref_t<decltype(c)>::persistence == Persistence::state), ...);
      },
      World{}.components);
  CHECK(state >= 25); // the particles, contacts, clock, diagnostics, inlet, probes, gas, coupling
}

TEST_CASE("a restart file holds every evolving component with each field it declares") {
  // A coupled pipe with an inlet, run 10 ms: every state component is in use.
  Simulation sim(test::scene(
      "tests/scenes/pipe_inlet.toml",
      {"gas.model=traditional", "gas.inlet_velocity=11.9", "gas.dt=5e-4", "scene.duration=0.01"}));
  for (int k = 0; k < 20; ++k)
    REQUIRE(sim.advance_tick());
  const std::string path = test::temp_dir("component_fields") + "/checkpoint.h5";
  write_checkpoint(sim, path);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  std::size_t checked = 0;
  std::apply(
      [&](auto&... component) {
        auto one = [&](auto& c) {
          using C = std::remove_cvref_t<decltype(c)>;
          std::string group = "/";
          group += C::component_name;
          if constexpr (C::persistence == Persistence::state) {
            CHECK_MESSAGE(exists(file, group), group);
            for_each_field(c, [&](std::string_view f, const auto& m) {
              std::vector<std::string> sets;
              datasets_of(group + "/" + std::string(f), m, sets);
              for (const auto& s : sets) {
                CHECK_MESSAGE(exists(file, s), s);
                ++checked;
              }
            });
          } else {
            CHECK_MESSAGE(!exists(file, group), group); // rebuilt from the scene, not stored
          }
        };
        (one(component), ...);
      },
      sim.world().components);
  H5Fclose(file);
  CHECK(checked > 150);
}

TEST_CASE("a declared field comes back from the restart file: the overlap record") {
  // The worst overlap and the energy growth feed summary.json's stability section; a
  // restarted run lost them until they were declared (format 5).
  const Params params = test::scene("tests/scenes/pipe_inlet.toml", {"scene.duration=0.01"});
  Simulation a(params);
  REQUIRE(a.advance(10));
  auto& d = a.world().get<Diagnostics>();
  d.worst_overlap.kind = "overlap";
  d.worst_overlap.particle_id = 17;
  d.worst_overlap.value = 0.0123;
  d.worst_overlap.position = Vec3(1, 2, 3);
  d.max_energy_growth = 4.5e-3;
  const std::string path = test::temp_dir("component_fields_back") + "/checkpoint.h5";
  write_checkpoint(a, path);
  Simulation b(params);
  read_checkpoint(b, params, path);
  const auto& e = b.world().get<Diagnostics>();
  CHECK(e.worst_overlap.kind == "overlap");
  CHECK(e.worst_overlap.particle_id == 17);
  CHECK(e.worst_overlap.value == 0.0123);
  CHECK(e.worst_overlap.position == Vec3(1, 2, 3));
  CHECK(e.max_energy_growth == 4.5e-3);
  CHECK(b.world().get<DemClock>().step == 10);
  CHECK(b.world().get<ParticleState>().size() == a.world().get<ParticleState>().size());
}
