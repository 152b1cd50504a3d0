// SPDX-License-Identifier: MIT
#include "engine/scene/particle_file.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "engine/scene/params.hpp"
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace elbow {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return out;
}

std::vector<InitialParticle> read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open particle file", path));
  std::string line;
  std::size_t line_no = 0;
  std::map<std::string, std::size_t> column;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto names = split(line);
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (column.count(names[c]))
        throw InputError(fmt::format("{}:{}: {}: duplicate column", path, line_no, names[c]));
      column[names[c]] = c;
    }
    break;
  }
  if (column.empty()) throw InputError(fmt::format("{}: empty particle file (no header)", path));
  static const std::set<std::string> known = {"x",      "y",  "z",  "vx", "vy", "vz",
                                              "radius", "wx", "wy", "wz", "id"};
  for (const auto& [name, c] : column)
    if (!known.count(name))
      throw InputError(fmt::format("{}:{}: {}: unknown column (expected x, y, z, vx, vy, vz, "
                                   "radius and optionally wx, wy, wz, id)",
                                   path, line_no, name));
  for (const char* required : {"x", "y", "z", "vx", "vy", "vz", "radius"})
    if (!column.count(required))
      throw InputError(
          fmt::format("{}:{}: {}: required column is missing", path, line_no, required));
  std::vector<InitialParticle> out;
  std::set<std::uint64_t> ids;
  const bool has_id = column.count("id") > 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = split(line);
    if (cells.size() != column.size())
      throw InputError(fmt::format("{}:{}: row has {} values, the header names {}", path, line_no,
                                   cells.size(), column.size()));
    auto value = [&](const char* name, double fallback) {
      auto it = column.find(name);
      if (it == column.end()) return fallback;
      const std::string& s = cells[it->second];
      double v = 0;
      const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v))
        throw InputError(
            fmt::format("{}:{}: {}: '{}' is not a finite number", path, line_no, name, s));
      return v;
    };
    InitialParticle p;
    p.position = {value("x", 0), value("y", 0), value("z", 0)};
    p.velocity = {value("vx", 0), value("vy", 0), value("vz", 0)};
    p.angular_velocity = {value("wx", 0), value("wy", 0), value("wz", 0)};
    p.radius = value("radius", 0);
    if (!(p.radius > 0))
      throw InputError(fmt::format("{}:{}: radius: {:g} must be > 0", path, line_no, p.radius));
    const double id = has_id ? value("id", 0) : double(out.size());
    if (id < 0 || id != std::floor(id) || id > 9.007199254740992e15)
      throw InputError(
          fmt::format("{}:{}: id: {:g} must be a non-negative integer", path, line_no, id));
    p.id = std::uint64_t(id);
    p.line = line_no;
    if (!ids.insert(p.id).second)
      throw InputError(fmt::format("{}:{}: id: {} appears twice", path, line_no, p.id));
    out.push_back(p);
  }
  if (column.empty()) throw InputError(fmt::format("{}: empty particle file (no header)", path));
  return out;
}

} // namespace

std::vector<InitialParticle> read_particle_file(const std::string& path) {
  if (path.size() > 3 && path.substr(path.size() - 3) == ".h5") {
    const SnapshotData d = read_snapshot(path);
    std::vector<InitialParticle> out(d.radius.size());
    for (std::size_t k = 0; k < out.size(); ++k) {
      out[k].position = {d.position[3 * k], d.position[3 * k + 1], d.position[3 * k + 2]};
      out[k].velocity = {d.velocity[3 * k], d.velocity[3 * k + 1], d.velocity[3 * k + 2]};
      out[k].angular_velocity = {d.angular_velocity[3 * k], d.angular_velocity[3 * k + 1],
                                 d.angular_velocity[3 * k + 2]};
      out[k].radius = d.radius[k];
      out[k].id = d.id[k];
      if (!(out[k].radius > 0) || !out[k].position.allFinite() || !out[k].velocity.allFinite())
        throw InputError(
            fmt::format("{}: particle {}: non-finite state or radius <= 0", path, d.id[k]));
    }
    return out;
  }
  return read_csv(path);
}

} // namespace elbow
