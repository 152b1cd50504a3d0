// SPDX-License-Identifier: MIT
#include "engine/app/sweep.hpp"
#include "engine/core/input_error.hpp"
#include "engine/io/probe_output.hpp"
#include "engine/run/summary.hpp"
#include "engine/scene/params.hpp"
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace elbow {
namespace {

using nlohmann::json;

double parse_number(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw InputError(fmt::format("--vary {}: '{}' is not a number", option, text));
  return v;
}

struct Case {
  std::string name, dir;
  std::vector<std::string> set; // the varied keys' overrides
  bool done_before = false;
  int exit_code = -1;
  double seconds = 0;
  json summary;
};

// A case's folder is named after its values ("gas.inlet_velocity=12,scene.seed=2", quotes
// dropped, any other character outside [A-Za-z0-9._=+-] as '_'), so that a sweep widened
// later finds the cases it already has.
std::string case_folder_name(const std::vector<std::string>& set) {
  std::string name;
  for (const auto& s : set) {
    if (!name.empty()) name += ',';
    for (char ch : s) {
      if (ch == '"' || ch == '\'') continue;
      const bool ok = std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' ||
                      ch == '=' || ch == '+' || ch == '-';
      name += ok ? ch : '_';
    }
  }
  return name;
}

std::vector<std::string> all_overrides(const SweepOptions& o, const Case& c) {
  std::vector<std::string> v = o.common;
  v.insert(v.end(), c.set.begin(), c.set.end());
  return v;
}

// The summary of a case folder, null if it has none that parses.
json read_summary(const std::string& dir) {
  std::ifstream f(dir + "/summary.json");
  if (!f) return json();
  try {
    return json::parse(f);
  } catch (const json::exception&) {
    return json();
  }
}

bool completed_with(const json& s, const std::vector<std::string>& overrides) {
  return s.is_object() && s.value("status", "") == "completed" && s.contains("overrides") &&
         s["overrides"] == json(overrides);
}

pid_t spawn_case(const SweepOptions& o, const Case& c) {
  std::vector<std::string> args = {o.binary,  "run",       o.scene,
                                   "--out",   c.dir,       "--force",
                                   "--quiet", "--threads", std::to_string(o.threads)};
  for (const auto& s : all_overrides(o, c))
    args.insert(args.end(), {"--set", s});
  std::vector<char*> argv;
  for (auto& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = c.dir + ".log";
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int err = posix_spawn(&pid, o.binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0)
    throw InputError(fmt::format("{}: cannot start a case: {}", o.binary, std::strerror(err)));
  return pid;
}

double number_or_nan(const json& j, std::initializer_list<const char*> path) {
  const json* at = &j;
  for (const char* k : path) {
    if (!at->is_object() || !at->contains(k)) return std::nan("");
    at = &(*at)[k];
  }
  return at->is_number() ? at->get<double>() : std::nan("");
}

json case_row(const Case& c, const std::vector<SweepAxis>& axes, std::size_t index) {
  const json& s = c.summary;
  const double dp = number_or_nan(s, {"gas", "pressure_drop_Pa"});
  const double L = number_or_nan(s, {"gas", "pressure_drop_stations_m"});
  json row{{"case", c.name},
           {"status", s.is_object() ? s.value("status", "failed") : "failed"},
           {"exit_code", c.exit_code},
           {"pressure_drop_Pa", dp},
           {"pressure_gradient_Pa_m", dp / L},
           {"gas_velocity_m_s", number_or_nan(s, {"line", "gas_velocity_m_s"})},
           {"solids_rate_kg_h", number_or_nan(s, {"line", "solids_rate_kg_h"})},
           {"mass_loading", number_or_nan(s, {"line", "mass_loading"})},
           {"wall_time_s", number_or_nan(s, {"wall_time"})},
           {"flow_regime", s.is_object() && s.contains("flow_regime") ? s["flow_regime"] : json()}};
  json values = json::object();
  std::size_t stride = 1;
  for (std::size_t a = axes.size(); a-- > 0;) {
    values[axes[a].key] = axes[a].values[(index / stride) % axes[a].values.size()];
    stride *= axes[a].values.size();
  }
  row["values"] = values;
  for (auto& [k, v] : row.items())
    if (v.is_number_float() && !std::isfinite(v.get<double>())) v = nullptr;
  return row;
}

std::string csv_number(const json& v) {
  return v.is_number() ? fmt::format("{:.6g}", v.get<double>()) : "";
}

} // namespace

SweepAxis parse_sweep_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError(fmt::format("--vary {}: expected KEY=START:STOP:STEP or KEY=V1,V2,...", text));
  SweepAxis axis{text.substr(0, eq), {}};
  const std::string spec = text.substr(eq + 1);
  if (spec.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::size_t from = 0;
    for (std::size_t at; (at = spec.find(':', from)) != std::string::npos; from = at + 1)
      parts.push_back(spec.substr(from, at - from));
    parts.push_back(spec.substr(from));
    if (parts.size() != 3)
      throw InputError(fmt::format("--vary {}: a range is START:STOP:STEP", text));
    const double start = parse_number(parts[0], text), stop = parse_number(parts[1], text),
                 step = parse_number(parts[2], text);
    if (!(step > 0) || stop < start)
      throw InputError(
          fmt::format("--vary {}: the step must be positive and STOP not below START", text));
    const double n = std::floor((stop - start) / step + 1e-6);
    if (n > 999) throw InputError(fmt::format("--vary {}: more than 1000 values", text));
    for (int k = 0; k <= int(n); ++k)
      axis.values.push_back(fmt::format("{:.12g}", start + k * step));
  } else {
    std::size_t from = 0;
    for (std::size_t at;; from = at + 1) {
      at = spec.find(',', from);
      const std::string v = spec.substr(from, at == std::string::npos ? at : at - from);
      if (v.empty()) throw InputError(fmt::format("--vary {}: an empty value", text));
      axis.values.push_back(v);
      if (at == std::string::npos) break;
    }
  }
  return axis;
}

std::vector<std::vector<std::string>> sweep_cases(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<std::string>> cases = {{}};
  for (const SweepAxis& a : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& c : cases)
      for (const auto& v : a.values) {
        next.push_back(c);
        next.back().push_back(a.key + "=" + v);
      }
    cases = std::move(next);
  }
  return cases;
}

json run_sweep(const SweepOptions& o) {
  const auto combos = sweep_cases(o.axes);
  std::vector<Case> cases;
  for (std::size_t k = 0; k < combos.size(); ++k) {
    Case c;
    c.set = combos[k];
    c.name = case_folder_name(c.set);
    c.dir = o.out_dir + "/" + c.name;
    try { // a bad key or value fails before any run
      Params::load(o.scene, all_overrides(o, c));
    } catch (const InputError& e) {
      std::string what = e.what(); // name the varied key's option as typed
      for (const auto& s : c.set)
        if (what.rfind("--set " + s, 0) == 0) what = "--vary" + what.substr(5);
      throw InputError(what);
    }
    cases.push_back(std::move(c));
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec)
    throw InputError(
        fmt::format("{}: cannot create the sweep folder: {}", o.out_dir, ec.message()));
  std::size_t earlier = 0;
  for (Case& c : cases) {
    const json s = read_summary(c.dir);
    if (completed_with(s, all_overrides(o, c))) {
      c.done_before = true, c.summary = s, c.exit_code = 0;
      ++earlier;
    }
  }
  fmt::print("sweep: {} cases, {} completed earlier; running {} with {} at a time, {} thread(s) "
             "each\n",
             cases.size(), earlier, cases.size() - earlier, o.jobs, o.threads);
  std::fflush(stdout);
  using Clock = std::chrono::steady_clock;
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
  std::size_t next = 0, finished = earlier;
  auto pending = [&] {
    while (next < cases.size() && cases[next].done_before)
      ++next;
    return next < cases.size();
  };
  while (pending() || !running.empty()) {
    while (int(running.size()) < o.jobs && pending()) {
      running[spawn_case(o, cases[next])] = {next, Clock::now()};
      ++next;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    Case& c = cases[it->second.first];
    c.seconds = std::chrono::duration<double>(Clock::now() - it->second.second).count();
    c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    running.erase(it);
    c.summary = read_summary(c.dir);
    ++finished;
    std::string set;
    for (const auto& s : c.set)
      set += (set.empty() ? "" : " ") + s;
    const double dp = number_or_nan(c.summary, {"gas", "pressure_drop_Pa"});
    if (c.exit_code == 0)
      fmt::print("[{}/{}] {}: completed in {:.0f} s{}\n", finished, cases.size(), set, c.seconds,
                 std::isfinite(dp) ? fmt::format(", pressure drop {:.4g} Pa", dp) : "");
    else
      fmt::print("[{}/{}] {}: exit code {} after {:.0f} s, see {}.log\n", finished, cases.size(),
                 set, c.exit_code, c.seconds, c.dir);
    std::fflush(stdout);
  }
  // Collect: one row per case; the minimum of the pressure gradient along the first key for
  // each combination of the others.
  json rows = json::array();
  for (std::size_t k = 0; k < cases.size(); ++k)
    rows.push_back(case_row(cases[k], o.axes, k));
  json minima = json::array();
  const std::size_t n0 = o.axes.front().values.size(), groups = cases.size() / n0;
  for (std::size_t g = 0; g < groups; ++g) {
    double best = INFINITY;
    std::size_t at = 0, i_best = 0;
    for (std::size_t i = 0; i < n0; ++i) {
      const json& r = rows[i * groups + g];
      if (r["status"] != "completed" || !r["pressure_gradient_Pa_m"].is_number()) continue;
      if (r["pressure_gradient_Pa_m"].get<double>() < best)
        best = r["pressure_gradient_Pa_m"].get<double>(), at = i * groups + g, i_best = i;
    }
    if (!std::isfinite(best)) continue;
    json m{{"case", rows[at]["case"]},
           {"values", rows[at]["values"]},
           {"pressure_gradient_Pa_m", best},
           {"at_range_end", i_best == 0 || i_best + 1 == n0}};
    minima.push_back(m);
    fmt::print("minimum pressure drop per metre {:.4g} Pa/m at {} = {}{}\n", best,
               o.axes.front().key, rows[at]["values"][o.axes.front().key].get<std::string>(),
               m["at_range_end"].get<bool>() ? " (at the end of the range: widen it to see the "
                                               "minimum)"
                                             : "");
  }
  json axes = json::array();
  for (const SweepAxis& a : o.axes)
    axes.push_back({{"key", a.key}, {"values", a.values}});
  json summary{
      {"scene", o.scene}, {"set", o.common}, {"axes", axes}, {"cases", rows}, {"minima", minima}};
  {
    std::ofstream csv(o.out_dir + "/sweep.csv.part");
    csv << "case";
    for (const SweepAxis& a : o.axes)
      csv << "," << a.key;
    csv << ",status,exit_code,pressure_drop_Pa,pressure_gradient_Pa_m,gas_velocity_m_s,"
           "solids_rate_kg_h,mass_loading,wall_time_s,flow_regime\n";
    for (const json& r : rows) {
      csv << r["case"].get<std::string>();
      for (const SweepAxis& a : o.axes)
        csv << "," << r["values"][a.key].get<std::string>();
      csv << "," << r["status"].get<std::string>() << "," << r["exit_code"].get<int>();
      for (const char* k : {"pressure_drop_Pa", "pressure_gradient_Pa_m", "gas_velocity_m_s",
                            "solids_rate_kg_h", "mass_loading", "wall_time_s"})
        csv << "," << csv_number(r[k]);
      csv << "," << (r["flow_regime"].is_string() ? r["flow_regime"].get<std::string>() : "");
      csv << "\n";
    }
    csv.close();
    if (!csv) throw InputError(o.out_dir + "/sweep.csv: cannot write (disk full?)");
    std::filesystem::rename(o.out_dir + "/sweep.csv.part", o.out_dir + "/sweep.csv");
  }
  write_json_atomically(o.out_dir + "/sweep.json", summary);
  std::filesystem::remove(o.out_dir + "/sweep.png");
  if (o.plot) run_plot_script("scripts/plot_sweep.py", "sweep plot", o.out_dir, o.scene);
  return summary;
}

} // namespace elbow
