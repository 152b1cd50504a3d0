// SPDX-License-Identifier: MIT
// Validated scene parameters: a TOML file plus --set overrides, checked against the key
// declaration (engine/scene/scene_keys.hpp), with the source location of every value.
#pragma once
#include "components/vec3.hpp"
#include "engine/core/input_error.hpp"
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace elbow {

using ParamValue = std::variant<double, std::int64_t, bool, std::string, Vec3>;

struct ParamEntry {
  ParamValue value;
  std::string where; // "file:line" or "--set key=value"; "default" for defaults
  bool given = false;
};

class Params {
public:
  // Parses and validates FILE with the overrides ("key=value", value in TOML syntax; a
  // bare word is taken as a string). Throws InputError on any problem.
  // `shown_as`: the name messages give the file (default: `file`), e.g. the scene a user
  // asked for while its unfinished copy `file` is checked.
  static Params load(const std::string& file, const std::vector<std::string>& overrides,
                     const std::string& shown_as = "");

  double real(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& text(const std::string& key) const;
  Vec3 vec3(const std::string& key) const;
  bool has(const std::string& key) const; // present (given or defaulted)
  bool given(const std::string& key) const;
  std::size_t count(const std::string& array) const; // tables in a [[array]]
  static std::string element(const std::string& array, std::size_t i, const std::string& field);
  // An InputError located at the key's source ("FILE:LINE: key: message").
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  const std::string& file() const { return file_; }
  const std::map<std::string, ParamEntry>& entries() const { return entries_; }
  // The resolved configuration as TOML text (written into every output).
  std::string resolved_toml() const;
  // The value of a key as a TOML literal (exact: reals with 17 digits).
  std::string literal(const std::string& key) const;

private:
  std::string file_;
  std::map<std::string, ParamEntry> entries_;
  std::map<std::string, std::size_t> array_counts_;
  const ParamEntry& at(const std::string& key) const;
  friend struct ParamsBuilder;
};

} // namespace elbow
