// SPDX-License-Identifier: MIT
#include "engine/io/checkpoint.hpp"
#include "engine/core/world.hpp"
#include "engine/io/hdf5_archive.hpp"
#include "engine/io/hdf5_files.hpp"
#include "engine/io/quiet_hdf5.hpp"
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <sstream>
#include <unistd.h>

namespace elbow {
namespace {

// Every component whose state evolves (Persistence::state), in the order of the registry,
// with the fields it declares (components/fields.hpp). Scene components come from the
// scene, whose keys the header hashes; derived ones are recomputed from the state.
void archive_world(Archive& a, World& w, bool& set_up) {
  std::apply(
      [&](auto&... c) {
        auto one = [&](auto& component) {
          if constexpr (std::remove_cvref_t<decltype(component)>::persistence == Persistence::state)
            a.component(component);
        };
        (one(c), ...);
      },
      w.components);
  a.begin("Simulation");
  a.field("set_up", set_up);
}

CheckpointHeader header_of(hid_t f, const std::string& path) {
  CheckpointHeader h;
  std::string kind;
  if (!read_attr(f, "elbow_file", kind) || kind != "restart")
    throw InputError(
        fmt::format("{}: not an Elbow restart file (no elbow_file = \"restart\")", path));
  if (!read_attr(f, "format_version", h.format_version))
    throw InputError(fmt::format("{}: no format_version (corrupted file?)", path));
  if (h.format_version != checkpoint_format_version)
    throw InputError(fmt::format("{}: restart format version {} is not the {} this Elbow reads",
                                 path, h.format_version, checkpoint_format_version));
  std::uint64_t scene_hash = 0;
  if (!read_attr(f, "scene_file", h.scene_file) ||
      !read_attr(f, "restart_config", h.restart_config) ||
      !read_attr(f, "scene_hash", scene_hash) || !read_attr(f, "ticks", h.ticks) ||
      !read_attr(f, "time", h.time))
    throw InputError(fmt::format("{}: incomplete header (corrupted file?)", path));
  std::string overrides;
  if (!read_attr(f, "overrides", overrides))
    throw InputError(fmt::format("{}: incomplete header (corrupted file?)", path));
  std::istringstream lines(overrides);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) h.overrides.push_back(line);
  if (text_hash(h.restart_config) != scene_hash)
    throw InputError(
        fmt::format("{}: the recorded scene does not match its hash (corrupted file)", path));
  return h;
}

// Opens PATH read-only, refusing what HDF5 cannot open (missing, truncated, not HDF5).
hid_t open_for_reading(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(fmt::format("{}: no such restart file", path));
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw InputError(fmt::format("{}: not an HDF5 file (truncated or corrupted?)", path));
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    throw InputError(fmt::format("{}: cannot open as HDF5 (truncated or corrupted?)", path));
  return f;
}

void fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

} // namespace

void write_checkpoint(const World& world_in, const CheckpointRecord& record,
                      const std::string& path) {
  QuietHdf5 quiet;
  const std::string part = path + ".part";
  {
    H5Handle f(H5Fcreate(part.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (f.id < 0) throw InputError(fmt::format("{}: cannot create restart file", path));
    // An unfinished file is removed (the previous checkpoint, if any, stays in place).
    struct Unfinished {
      H5Handle& f;
      const std::string& part;
      ~Unfinished() {
        if (f.id >= 0) abandon_hdf5_file(f.id, part), f.id = -1;
      }
    } unfinished{f, part};
    Archive a(f.id, true, path);
    // The archive only reads the components when writing; the World is not changed.
    World& world = const_cast<World&>(world_in);
    bool set_up = record.set_up;
    archive_world(a, world, set_up);
    const std::string& config = record.restart_config;
    write_attr(f.id, "elbow_file", std::string("restart"));
    write_attr(f.id, "format_version", checkpoint_format_version);
    write_attr(f.id, "scene_file", record.scene_file);
    write_attr(f.id, "restart_config", config);
    write_attr(f.id, "overrides", record.overrides);
    write_attr(f.id, "scene_hash", text_hash(config));
    write_attr(f.id, "ticks", record.ticks);
    write_attr(f.id, "time", record.time);
    write_attr(f.id, "content_hash", a.hash());
    if (H5Fflush(f.id, H5F_SCOPE_GLOBAL) < 0)
      throw InputError(fmt::format("{}: cannot write restart file (disk full?)", path));
    const herr_t closed = H5Fclose(f.id);
    f.id = -1;
    if (closed < 0) {
      std::remove(part.c_str());
      throw InputError(fmt::format("{}: cannot write restart file (disk full?)", path));
    }
  }
  fsync_path(part, O_RDONLY);
  std::error_code ec;
  std::filesystem::rename(part, path, ec);
  if (ec) throw InputError(fmt::format("{}: cannot rename into place: {}", path, ec.message()));
  const std::string dir = std::filesystem::path(path).parent_path().string();
  fsync_path(dir.empty() ? "." : dir, O_RDONLY | O_DIRECTORY);
}

CheckpointHeader read_checkpoint_header(const std::string& path) {
  QuietHdf5 quiet;
  H5Handle f(open_for_reading(path), H5Fclose);
  return header_of(f.id, path);
}

bool read_checkpoint_state(World& world, const std::string& path) {
  QuietHdf5 quiet;
  H5Handle f(open_for_reading(path), H5Fclose);
  header_of(f.id, path);
  std::uint64_t stored = 0;
  if (!read_attr(f.id, "content_hash", stored))
    throw InputError(fmt::format("{}: no content_hash (corrupted file?)", path));
  bool set_up = false;
  Archive a(f.id, false, path);
  archive_world(a, world, set_up);
  if (a.hash() != stored)
    throw InputError(fmt::format("{}: content hash mismatch: the file is corrupted", path));
  // Sizes that must agree (a file with a matching hash was written by Elbow, so this only
  // guards against a damaged writer).
  const std::size_t n = world.get<ParticleProperties>().size();
  const auto& s = world.get<ParticleState>();
  const auto& wc = world.get<WallContacts>();
  const auto& nl = world.get<NeighbourList>();
  if (s.size() != n || s.velocity.size() != n || s.angular_velocity.size() != n ||
      wc.particles() != n || wc.wall.size() != n * WallContacts::slots ||
      (!nl.offsets.empty() &&
       (nl.offsets.back() != nl.partner.size() || nl.offsets.size() > n + 1)))
    throw InputError(fmt::format("{}: component sizes disagree (corrupted file)", path));
  for (auto p : nl.partner)
    if (p >= n) throw InputError(fmt::format("{}: neighbour list points past the particles", path));
  return set_up;
}

} // namespace elbow
