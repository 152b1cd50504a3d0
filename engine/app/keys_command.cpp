// SPDX-License-Identifier: MIT
// `elbow keys [PREFIX]`: the reference of every scene key (markdown, as docs/scene_keys.md),
// or of one key or section, from the one key table (engine/scene/scene_keys.hpp).
#include "engine/app/keys_command.hpp"
#include "engine/app/exit_codes.hpp"
#include "engine/scene/params.hpp"
#include "engine/scene/scene_keys.hpp"
#include "engine/scene/suggest.hpp"
#include <fmt/format.h>

namespace elbow {

void add_keys_command(CLI::App& elbow, KeysCommand& c) {
  c.app = elbow.add_subcommand(
      "keys", "Print the reference of all scene keys (markdown), or of one key or section");
  c.app->add_option("prefix", c.prefix, "A key (inlet.mass_flux) or a section (inlet, probe)");
}

int run_keys_command(const KeysCommand& c) {
  if (c.prefix.empty()) {
    fmt::print("{}", scene_keys_markdown());
    return exit_ok;
  }
  const std::string text = scene_keys_text(c.prefix);
  if (text.empty()) {
    std::vector<std::string> names;
    for (const auto& k : scene_keys())
      names.emplace_back(k.name);
    const std::string near = nearest_name(c.prefix, names);
    throw InputError(fmt::format("keys {}: no such key or section{}", c.prefix,
                                 near.empty() ? "" : fmt::format(" (did you mean {}?)", near)));
  }
  fmt::print("{}", text);
  return exit_ok;
}

} // namespace elbow
