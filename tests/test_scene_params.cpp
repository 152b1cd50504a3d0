// SPDX-License-Identifier: MIT
// The typed scene parameters (engine/scene/scene_params.hpp) against the one key table: the
// bindings must name every key of the table once, with the table's type, and be optional
// exactly where the table lets a key be absent; and the parsed values must be the scene's.
#include "engine/scene/scene_keys.hpp"
#include "engine/scene/scene_params.hpp"
#include "support.hpp"
#include <doctest/doctest.h>
#include <map>

using namespace elbow;

TEST_CASE("the typed parameters bind every key of the key table once, with its type") {
  std::map<std::string, BoundKey> bound;
  for (const BoundKey& b : bound_keys()) {
    CHECK_MESSAGE(!bound.count(b.name), "bound twice: " << b.name);
    bound[b.name] = b;
  }
  std::size_t table = 0;
  for (const KeySpec& k : scene_keys()) {
    ++table;
    const std::string name(k.name);
    CAPTURE(name);
    REQUIRE_MESSAGE(bound.count(name), "not bound to a typed member: " << name);
    const BoundKey& b = bound[name];
    const KeyType expected = k.type == KeyType::choice ? KeyType::text : k.type;
    CHECK(b.type == expected);
    CHECK(b.optional == k.optional); // absent only where the table allows it
  }
  CHECK(bound.size() == table); // and no binding without a key
}

TEST_CASE("the typed parameters of a shipped scene are its values") {
  const Params p = test::scene("scenes/hv_bend.toml", {"dem.dt=4e-6", "probe[1].bins=12"});
  const SceneParams sp = typed_parameters(p);
  CHECK(sp.dem.dt == 4e-6);
  CHECK(sp.scene.duration == p.real("scene.duration"));
  CHECK(sp.gas.model == p.text("gas.model"));
  CHECK(sp.gas.inlet_velocity == p.real("gas.inlet_velocity"));
  CHECK(sp.coupling.overlap == p.boolean("coupling.overlap"));
  CHECK(sp.particle_material.shear_modulus == p.real("material.particle.shear_modulus"));
  REQUIRE(sp.geometry.diameter.has_value());
  CHECK(*sp.geometry.diameter == p.real("geometry.diameter"));
  REQUIRE(sp.geometry.segment.size() == p.count("geometry.segment"));
  CHECK(sp.geometry.segment[1].kind == "bend");
  CHECK(sp.geometry.segment[1].turn.has_value());
  CHECK_FALSE(sp.geometry.segment[0].turn.has_value()); // a straight leg has none
  REQUIRE(sp.probe.size() == p.count("probe"));
  CHECK(sp.probe[1].bins == 12);
  CHECK_FALSE(sp.inlet.end.has_value());
  CHECK_FALSE(sp.particles.file.has_value());
  CHECK(sp.particle.empty());
}
