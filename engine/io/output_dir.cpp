// SPDX-License-Identifier: MIT
#include "engine/io/output_dir.hpp"
#include "engine/core/input_error.hpp"
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

namespace elbow {
namespace {

// The files an earlier run in DIR wrote, as its summary.json lists them ("files"), by name in
// DIR: removed before a --force run, so that none of them is left stale (e.g. gas snapshots
// beyond the new run's last). Nothing else is touched, and nothing at all when there is no
// readable summary (an unreadable one is the earlier run's problem, not a reason to refuse).
void remove_earlier_outputs(const std::string& dir) {
  namespace fs = std::filesystem;
  std::ifstream in(dir + "/summary.json");
  if (!in) return;
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (!summary.is_object() || !summary.contains("files") || !summary["files"].is_array()) return;
  std::error_code ec;
  for (const auto& entry : summary["files"]) {
    if (!entry.is_string()) continue;
    const fs::path name = fs::path(entry.get<std::string>()).filename();
    if (name.empty() || name == "." || name == "..") continue;
    const fs::path file = fs::path(dir) / name;
    if (fs::is_regular_file(fs::symlink_status(file, ec))) fs::remove(file, ec);
  }
}

} // namespace

void prepare_output_dir(const std::string& dir, bool force, bool continuing) {
  namespace fs = std::filesystem;
  auto fail = [&](const std::string& what) {
    throw InputError(fmt::format("--out {}: {}", dir, what));
  };
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) fail("exists and is not a folder; choose another --out");
    const bool empty = fs::is_empty(dir, ec);
    if (ec) fail(fmt::format("cannot read the folder: {}", ec.message()));
    if (!empty && !force && !continuing)
      fail("the folder already holds files (an earlier run?); use --force to overwrite them, "
           "or choose another --out");
    if (!empty && force && !continuing) remove_earlier_outputs(dir);
  } else {
    fs::create_directories(dir, ec);
    if (ec) fail(fmt::format("cannot create the folder: {}", ec.message()));
  }
  // Writable? (a read-only mount or permissions show only here)
  const std::string probe = dir + "/.elbow_write_test";
  const int fd = ::open(probe.c_str(), O_CREAT | O_WRONLY | O_TRUNC, 0644);
  if (fd < 0) fail(fmt::format("cannot write in the folder: {}", std::strerror(errno)));
  const bool wrote = ::write(fd, "x", 1) == 1;
  const int err = errno;
  ::close(fd);
  ::unlink(probe.c_str());
  if (!wrote) fail(fmt::format("cannot write in the folder: {}", std::strerror(err)));
}

} // namespace elbow
