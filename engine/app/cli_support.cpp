// SPDX-License-Identifier: MIT
#include "engine/app/cli_support.hpp"
#include "engine/app/exit_codes.hpp"
#include "engine/scene/suggest.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace elbow {

std::string command_line(int argc, char** argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    std::string a = i == 0 ? std::string("elbow") : std::string(argv[i]);
    const bool plain =
        !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789-_./:=+,@%") == std::string::npos;
    if (!plain) {
      std::string q = "'";
      for (char c : a)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
      a = q + "'";
    }
    out += (i ? " " : "") + a;
  }
  return out;
}

const CLI::Validator& positive_finite() {
  static const CLI::Validator check(
      [](std::string& text) -> std::string {
        double v = 0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return fmt::format("'{}' is not a number", text);
        } catch (const std::exception&) {
          return fmt::format("'{}' is not a number", text);
        }
        if (!std::isfinite(v) || v <= 0)
          return fmt::format("{} must be a finite number above 0", text);
        return "";
      },
      "POSITIVE");
  return check;
}

std::optional<int> check_command_names(const CLI::App& app, int argc, char** argv) {
  const std::vector<std::string> commands = {"run",   "check", "graph", "keys",
                                             "study", "sweep", "new",   "help"};
  auto command_list = [&] {
    std::string text =
        "usage: elbow COMMAND [options]   (elbow COMMAND --help for its options)\ncommands:\n";
    for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      text += fmt::format("  {:<7} {}\n", sub->get_name(), sub->get_description());
    text += "  help    This list; `elbow help COMMAND` is `elbow COMMAND --help`\n";
    text += "  --version  The version and git revision\n";
    return text;
  };
  if (argc < 2 || std::string(argv[1]) == "help") {
    fmt::print("{}", command_list());
    return argc < 2 ? exit_bad_input : exit_ok;
  }
  if (const std::string first = argv[1];
      first[0] != '-' && std::find(commands.begin(), commands.end(), first) == commands.end()) {
    const std::string near = nearest_name(first, commands, 3);
    fmt::print(stderr, "elbow: '{}' is not a command{}\n{}", first,
               near.empty() ? "" : fmt::format(" (did you mean {}?)", near), command_list());
    return exit_bad_input;
  }

  // `elbow study`, `elbow new bogus`: what may follow.
  for (const char* group : {"study", "new"}) {
    if (argv[1] != std::string(group)) continue;
    const CLI::App* parent = app.get_subcommand(group);
    std::vector<std::string> names;
    std::string list;
    for (const auto* sub : parent->get_subcommands([](const CLI::App*) { return true; })) {
      names.push_back(sub->get_name());
      list += fmt::format("  elbow {} {:<9} {}\n", group, sub->get_name(), sub->get_description());
    }
    const std::string next = argc > 2 ? argv[2] : "";
    if (std::find(names.begin(), names.end(), next) != names.end() || next.rfind("-", 0) == 0)
      return {};
    const std::string near = nearest_name(next, names, 3);
    if (next.empty())
      fmt::print(stderr, "elbow {}: say which:\n{}", group, list);
    else
      fmt::print(stderr, "elbow {}: '{}' is not one of these{}:\n{}", group, next,
                 near.empty() ? "" : fmt::format(" (did you mean {}?)", near), list);
    return exit_bad_input;
  }

  return {};
}

} // namespace elbow
