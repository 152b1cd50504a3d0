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
  std::string_view name;          // dotted path; "[]" marks an element of a table array
  KeyType type = KeyType::real;
  std::string_view unit;          // SI unit, "-" when dimensionless
  std::string_view default_value; // TOML literal; empty = required (or absent if optional)
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::string_view choices; // for KeyType::choice: "a|b|c"
  std::string_view description;
  bool optional = false;    // no default and not required
  bool nonzero = false;     // vec3 that must not be the zero vector
  bool restart_safe = false; // may differ on restart (changes no physics of the state)
};

std::span<const KeySpec> scene_keys();
const KeySpec* find_key(std::string_view name);
std::string_view key_type_name(KeyType t);
std::string describe_range(const KeySpec& k);
// The markdown reference of all keys (docs/scene_keys.md is this text; a test keeps it so).
std::string scene_keys_markdown();

} // namespace elbow
