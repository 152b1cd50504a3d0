// SPDX-License-Identifier: MIT
#include "engine/io/data_files.hpp"
#include <filesystem>
#include <fmt/format.h>
#include <system_error>

namespace elbow {

std::string data_file(const std::string& relative) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot locate the running binary (/proc/self/exe)");
  const fs::path dir = exe.parent_path();
  const fs::path candidates[] = {dir / "share" / "elbow", dir.parent_path() / "share" / "elbow"};
  for (const fs::path& base : candidates)
    if (fs::exists(base / relative, ec)) return (base / relative).string();
  throw std::runtime_error("cannot find " + relative + " in " + candidates[0].string() + " or " +
                           candidates[1].string() +
                           " (build with scripts/build.sh, or install with cmake --install)");
}

std::optional<std::string> data_file_or_note(const std::string& relative, const std::string& what) {
  try {
    return data_file(relative);
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "note: {} not written ({})\n", what, e.what());
    return std::nullopt;
  }
}

} // namespace elbow
