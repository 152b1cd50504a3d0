// SPDX-License-Identifier: MIT
#include "engine/scene/restart_match.hpp"
#include "engine/scene/scene_keys.hpp"
#include <fmt/format.h>
#include <map>
#include <sstream>

namespace elbow {
namespace {

// Lines "key = value" of the two configs, for naming the first key that differs.
std::map<std::string, std::string> config_lines(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) {
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) out[line.substr(0, eq)] = line.substr(eq + 3);
  }
  return out;
}

// Whether `key` ("probe[2].bins" is looked up as "probe[].bins") may change on a restart.
bool restart_safe_key(const std::string& key) {
  std::string name;
  for (std::size_t i = 0; i < key.size(); ++i) {
    name += key[i];
    if (key[i] == '[')
      while (i + 1 < key.size() && key[i + 1] != ']')
        ++i;
  }
  const KeySpec* spec = find_key(name);
  return spec && spec->restart_safe;
}

} // namespace

std::string restart_config(const Params& params) {
  std::string out;
  for (const auto& [key, entry] : params.entries())
    if (!restart_safe_key(key)) out += fmt::format("{} = {}\n", key, params.literal(key));
  return out;
}

std::string given_overrides(const Params& params) {
  // Params records "--set key=value" as the origin of each overridden value; map order is
  // the key order, which is fine: each key is set once.
  std::string out;
  for (const auto& [key, entry] : params.entries())
    if (entry.where.rfind("--set ", 0) == 0) out += entry.where.substr(6) + "\n";
  return out;
}

void check_restart_matches(const Params& params, const CheckpointHeader& h,
                           const std::string& path) {
  const std::string config = restart_config(params);
  if (config != h.restart_config) {
    const auto mine = config_lines(config), theirs = config_lines(h.restart_config);
    for (const auto& [key, value] : mine) {
      auto it = theirs.find(key);
      if (it == theirs.end() || it->second != value)
        params.fail(key, fmt::format("{} here, {} in the restart file {}: a restart continues the "
                                     "same physics (only keys marked `May change on --restart` "
                                     "in `elbow keys` may differ)",
                                     value, it == theirs.end() ? "absent" : it->second, path));
    }
    // (a key made restart-safe since the file was written is in its config only)
    for (const auto& [key, value] : theirs)
      if (!mine.count(key) && !restart_safe_key(key))
        throw InputError(fmt::format("{}: {}: the restart file sets {} = {}, the scene does not",
                                     params.file(), key, key, value));
  }
}

} // namespace elbow
