// SPDX-License-Identifier: MIT
// The one declaration of every scene key: name, unit, type, default, range and meaning.
// It drives validation, error messages and the generated reference (`elbow keys`).
#pragma once
#include <limits>
#include <span>
#include <string>
#include <string_view>

namespace elbow {

enum class KeyType { real, integer, boolean, text, vec3, choice, table_array };

struct KeySpec {
  std::string_view name; // dotted path; "[]" marks an element of a table array
  KeyType type = KeyType::real;
  std::string_view unit;          // SI unit, "-" when dimensionless
  std::string_view default_value; // TOML literal; empty = required (or absent if optional)
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::string_view choices; // for KeyType::choice: "a|b|c"
  std::string_view description;
  bool optional = false;     // no default and not required
  bool nonzero = false;      // vec3 that must not be the zero vector
  bool restart_safe = false; // may differ on restart (changes no physics of the state)
  bool takes_auto = false;   // a real key that also takes the string "auto" (as auto_value)
};

// What a real key declared takes_auto holds when the scene says "auto" (its range is for
// numbers; every such key is non-negative, so -1 is never a number it could hold).
inline constexpr double auto_value = -1.0;

std::span<const KeySpec> scene_keys();

// A rule linking keys to one another (declared once, in engine/scene/scene_rules.cpp), on the
// typed parameters:
// `check` throws the InputError (Params::fail at the key to change) when the rule is broken.
class Params;
struct SceneParams;
struct SceneRule {
  std::string_view name;                            // short id, used by the tests
  std::string_view description;                     // for the generated reference
  void (*check)(const Params&, const SceneParams&); // typed: engine/scene/scene_params.hpp
};
std::span<const SceneRule> scene_rules();
// Checks every rule in declared order (Params::load does, after the per-key checks).
void check_scene_rules(const Params& params);
const KeySpec* find_key(std::string_view name);
std::string_view key_type_name(KeyType t);
std::string describe_range(const KeySpec& k);
// The markdown reference of all keys (docs/scene_keys.md is this text; a test keeps it so).
std::string scene_keys_markdown();
// `elbow keys PREFIX`: the key PREFIX, or every key of the section PREFIX ("inlet",
// "geometry.segment", "probe[]"), as plain text; empty when nothing matches.
std::string scene_keys_text(std::string_view prefix);

} // namespace elbow
