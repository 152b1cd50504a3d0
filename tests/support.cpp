// SPDX-License-Identifier: MIT
#include "tests/support.hpp"
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace elbow::test {

void set_power_law_profile(const FluidGrid& g, Vec3Array& u, double U, double R) {
  for (std::size_t c = 0; c < g.n_cells; ++c) {
    if (!g.active[0][c]) continue;
    const double y = g.origin[1] + (g.cj[c] + 0.5) * g.h;
    const double z = g.origin[2] + (g.ck[c] + 0.5) * g.h;
    u.x[c] = 1.2245 * U * std::pow(std::max(0.0, 1 - std::hypot(y, z) / R), 1 / 7.0); // 60/49 U
  }
}

std::string temp_dir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::temp_directory_path() /
                   fmt::format("elbow_test_{}_{}_{}", tag, getpid(), counter++);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string write_temp_file(const std::string& name, const std::string& text) {
  const std::string path = temp_dir("file") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

CliResult run_elbow(const std::string& args, double timeout_s) {
  const std::string limit = timeout_s > 0 ? fmt::format("timeout -s KILL {} ", timeout_s) : "";
  return run_shell(fmt::format("{}'{}' {}", limit, ELBOW_BINARY, args));
}

CliResult run_shell(const std::string& command) {
  CliResult r;
  const std::string cmd = "{ " + command + "; } 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0)
    r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int spawn_elbow(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv_s{ELBOW_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, ELBOW_BINARY, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? int(pid) : -1;
}

int wait_exit(int pid) {
  int status = 0;
  if (waitpid(pid_t(pid), &status, 0) != pid_t(pid)) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

} // namespace elbow::test
