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

// ---- One function per component: the fields that evolve during a run. Constant
// components (materials, walls, settings) come from the scene, whose hash is checked.

void io(Archive& a, ParticleState& s) {
  a.field("position", s.position);
  a.field("velocity", s.velocity);
  a.field("angular_velocity", s.angular_velocity);
}
void io(Archive& a, ParticleProperties& p) {
  a.field("radius", p.radius);
  a.field("mass", p.mass);
  a.field("inertia", p.inertia);
  a.field("material", p.material);
  a.field("id", p.id);
  a.field("birth_time", p.birth_time);
  a.field("version", p.version);
}
void io(Archive& a, ForceBuffer& f) {
  a.field("force", f.force);
  a.field("torque", f.torque);
}
void io(Archive& a, WallForces& f) {
  io(a, static_cast<ForceBuffer&>(f));
}
void io(Archive& a, ContactForces& f) {
  io(a, static_cast<ForceBuffer&>(f));
}
void io(Archive& a, FluidForces& f) {
  io(a, static_cast<ForceBuffer&>(f));
}
void io(Archive& a, WallContacts& c) {
  a.field("wall", c.wall);
  a.field("side", c.side);
  a.field("tangential", c.tangential);
  a.field("normal_force", c.normal_force);
  a.field("max_overlap", c.max_overlap);
  a.field("flags", c.flags);
  a.field("clearance", c.clearance);
  a.field("clearance_origin", c.clearance_origin);
  a.field("overflow", c.overflow);
}
void io(Archive& a, NeighbourList& l) { // the build scratch holds no state
  a.field("offsets", l.offsets);
  a.field("partner", l.partner);
  a.field("partner_id", l.partner_id);
  a.field("row_id", l.row_id);
  a.field("tangential", l.tangential);
  a.field("overlap", l.overlap);
  a.field("reference_position", l.reference_position);
  a.field("allowance", l.allowance);
  a.field("built_for_version", l.built_for_version);
  a.field("builds", l.builds);
  a.field("extensions", l.extensions);
  a.field("max_overlap_ratio", l.max_overlap_ratio);
  a.field("overlaps_over_limit", l.overlaps_over_limit);
  a.field("touching_entries", l.touching_entries);
}
void io(Archive& a, SimClock& c) {
  a.field("step", c.step);
  a.field("gas_step", c.gas_step);
  a.field("time", c.time);
}
void io(Archive& a, Diagnostics& d) {
  a.field("nan_count", d.nan_count);
  a.field("overlap_warnings", d.overlap_warnings);
  a.field("escapes", d.escapes);
  a.field("max_overlap_ratio", d.max_overlap_ratio);
  a.field("particle_steps", d.particle_steps);
  a.field("pipe_queries_skipped", d.pipe_queries_skipped);
  a.field("fatal", d.fatal);
  a.records("events", d.events, [](Archive& a, std::vector<TroubleEvent>& e) {
    std::vector<std::string> kind, where;
    std::vector<std::uint64_t> id, step;
    std::vector<double> time, value;
    Vec3Array x, v;
    for (const auto& t : e) {
      kind.push_back(t.kind), where.push_back(t.where), id.push_back(t.particle_id);
      step.push_back(t.step), time.push_back(t.time), value.push_back(t.value);
      x.push_back(t.position), v.push_back(t.velocity);
    }
    a.field("events.kind", kind), a.field("events.where", where), a.field("events.id", id);
    a.field("events.step", step), a.field("events.time", time), a.field("events.value", value);
    a.field("events.position", x), a.field("events.velocity", v);
    if (a.writing()) return;
    const std::size_t n = e.size();
    a.expect(kind.size() == n && where.size() == n && id.size() == n && step.size() == n &&
                 time.size() == n && value.size() == n && x.size() == n && v.size() == n,
             a.group() + "/events", "fields of different lengths");
    for (std::size_t k = 0; k < n; ++k)
      e[k] = TroubleEvent{kind[k], id[k], step[k], time[k], x.get(k), v.get(k), where[k], value[k]};
  });
}
void io(Archive& a, ImpactMonitor& m) {
  a.field("in_contact", m.in_contact);
  a.field("max_overlap", m.max_overlap);
  a.field("last_side", m.last_side);
  a.field("crossing_speeds", m.crossing_speeds);
  a.field("last_velocity", m.last_velocity);
  a.field("last_overlap", m.last_overlap);
  a.field("initial_speed", m.initial_speed);
  a.records("collisions", m.collisions, [](Archive& a, std::vector<Collision>& c) {
    std::vector<double> t0, t1, vin, vout, overlap;
    for (const auto& k : c)
      t0.push_back(k.t_begin), t1.push_back(k.t_end), vin.push_back(k.speed_in),
          vout.push_back(k.speed_out), overlap.push_back(k.max_overlap);
    a.field("collisions.t_begin", t0), a.field("collisions.t_end", t1);
    a.field("collisions.speed_in", vin), a.field("collisions.speed_out", vout);
    a.field("collisions.max_overlap", overlap);
    if (a.writing()) return;
    a.expect(t0.size() == c.size() && t1.size() == c.size() && vin.size() == c.size() &&
                 vout.size() == c.size() && overlap.size() == c.size(),
             a.group() + "/collisions", "fields of different lengths");
    for (std::size_t k = 0; k < c.size(); ++k)
      c[k] = Collision{t0[k], t1[k], vin[k], vout[k], overlap[k]};
  });
}
void io(Archive& a, Inlet& in) {
  std::ostringstream os;
  os << in.rng; // the engine's full state, as text (exact)
  std::string rng = os.str();
  a.field("rng", rng);
  if (!a.writing()) {
    std::istringstream is(rng);
    is >> in.rng;
    a.expect(!is.fail(), a.group() + "/rng", "not a random-engine state");
  }
  a.field("mass_owed", in.mass_owed);
  a.field("next_id", in.next_id);
  a.field("placement_retries", in.placement_retries);
  a.field("deferred_steps", in.deferred_steps);
}
void io(Archive& a, ParticleCounts& c) {
  a.field("inserted", c.inserted);
  a.field("inserted_mass", c.inserted_mass);
  a.field("removed_outlet", c.removed_outlet);
  a.field("removed_inlet", c.removed_inlet);
  a.field("escaped", c.escaped);
  a.field("insertion_time", c.insertion_time);
  a.field("residence_sum", c.residence_sum);
  a.field("residence_sum_sq", c.residence_sum_sq);
  a.field("residence_max", c.residence_max);
}
void io(Archive& a, ProbeSet& set) { // the probe layout comes from the scene
  std::uint64_t n = set.probes.size();
  a.field("count", n);
  a.expect(n == set.probes.size(), a.group(), "probe count differs from the scene's");
  for (std::size_t k = 0; k < set.probes.size(); ++k) {
    Probe& p = set.probes[k];
    const std::size_t bins = p.mass.size(), map = p.map_mass.size();
    auto name = [&](const char* f) { return fmt::format("{}.{}", k, f); };
    a.field(name("mass").c_str(), p.mass);
    a.field(name("speed_mass").c_str(), p.speed_mass);
    a.field(name("axial_mass").c_str(), p.axial_mass);
    a.field(name("map_mass").c_str(), p.map_mass);
    a.field(name("crossings").c_str(), p.crossings);
    a.field(name("back_crossings").c_str(), p.back_crossings);
    a.field(name("back_mass").c_str(), p.back_mass);
    a.expect(p.mass.size() == bins && p.speed_mass.size() == bins && p.axial_mass.size() == bins &&
                 p.map_mass.size() == map,
             a.group(), "probe bins differ from the scene's");
  }
}

// The gas state a step reads before it writes it (the other gas components are recomputed
// every step: forcing, face viscosity, advecting and predicted velocity, reports, the
// Poisson work vectors; the grid and the multigrid hierarchy come from the scene).
void io(Archive& a, GasVelocity& v) {
  a.field("u", v.u);
}
void io(Archive& a, GasCellVelocity& v) {
  a.field("uc", v.uc);
}
void io(Archive& a, GasPressure& p) {
  a.field("p", p.p);
  a.field("increment", p.increment);
}
void io(Archive& a, GasTurbulence& t) {
  a.field("nu_t", t.nu_t);
  a.field("u_tau", t.u_tau);
}
void io(Archive& a, GasVolumeFraction& f) {
  a.field("eps_g", f.eps_g);
  a.field("eps_g_prev", f.eps_g_prev);
}
void io(Archive& a, GasMomentumSource& s) {
  a.field("S", s.S);
  a.field("interval_end", s.interval_end);
}
void io(Archive& a, GasLimiterCounts& c, const std::string& prefix) {
  a.field((prefix + "nu_t_cap").c_str(), c.nu_t_cap);
  a.field((prefix + "wall_distance_floor").c_str(), c.wall_distance_floor);
  a.field((prefix + "log_law_floor").c_str(), c.log_law_floor);
}
void io(Archive& a, GasMonitor& m) {
  a.field("steps", m.steps);
  GasStepReport& r = m.last;
  a.field("last.poisson_iterations", r.poisson_iterations);
  a.field("last.poisson_residual", r.poisson_residual);
  a.field("last.max_cfl", r.max_cfl);
  a.field("last.max_cfl_sum", r.max_cfl_sum);
  a.field("last.convective_substeps", r.convective_substeps);
  a.field("last.convective_passes", r.convective_passes);
  a.field("last.diffusive_substeps", r.diffusive_substeps);
  a.field("last.inlet_flux", r.inlet_flux);
  a.field("last.outlet_flux", r.outlet_flux);
  a.field("last.max_divergence", r.max_divergence);
  io(a, r.limiters, "last.");
  a.field("poisson_iterations", m.poisson_iterations);
  a.field("max_poisson_iterations", m.max_poisson_iterations);
  a.field("max_poisson_residual", m.max_poisson_residual);
  a.field("max_cfl", m.max_cfl);
  a.field("max_convective_substeps", m.max_convective_substeps);
  a.field("max_mass_imbalance", m.max_mass_imbalance);
  a.field("max_divergence", m.max_divergence);
  a.field("non_finite", m.non_finite);
  io(a, m.limiters, "");
  a.field("time", m.time);
  a.field("pressure_drop", m.pressure_drop);
  a.field("inlet_flux", m.inlet_flux);
  a.field("outlet_flux", m.outlet_flux);
  a.field("exchange_interval_end", m.exchange_interval_end);
  a.field("exchange_received", m.exchange_received);
  const std::size_t n = m.time.size();
  a.expect(m.pressure_drop.size() == n && m.inlet_flux.size() == n && m.outlet_flux.size() == n,
           a.group(), "histories of different lengths");
}

// The coupling's state between ticks: each particle's gas state (its pending sums are zero
// at a tick boundary but kept for exactness), the accumulators, the drag coefficient and S
// the next gas step takes (with overlap, the last closed interval's), the frozen field the
// next DEM sub-steps read, and the report with its history. CellStencils are rebuilt at
// each refresh.
void io(Archive& a, ParticleGasState& g) {
  a.field("gas_velocity", g.gas_velocity);
  a.field("pressure_force", g.pressure_force);
  a.field("eps_g", g.eps_g);
  a.field("pending_force", g.pending_force);
  a.field("pending_beta", g.pending_beta);
  a.field("pending_position", g.pending_position);
  a.field("pending_steps", g.pending_steps);
  a.field("evaluated", g.evaluated);
}
void io(Archive& a, CouplingAccumulator& c) {
  a.field("S_sum", c.S_sum);
  a.field("B_sum", c.B_sum);
  a.field("deposited", c.deposited);
  a.field("felt", c.felt);
  a.field("felt_drag", c.felt_drag);
}
void io(Archive& a, GasDragCoefficient& d) {
  a.field("B", d.B);
  a.field("reference_u", d.reference_u);
}
void io(Archive& a, FrozenGasField& f) {
  a.field("u", f.u);
  a.field("uc", f.uc);
  a.field("grad_p", f.grad_p);
  a.field("eps_g", f.eps_g);
  a.field("time", f.time);
}
void io(Archive& a, CouplingReport& r) {
  a.field("refreshes", r.refreshes);
  a.field("wall_function", r.wall_function);
  a.field("no_friction_velocity", r.no_friction_velocity);
  a.field("no_fluid_face", r.no_fluid_face);
  a.field("unresolved", r.unresolved);
  a.field("eps_clamped", r.eps_clamped);
  a.field("min_eps_g", r.min_eps_g);
  a.field("leaving_deposits", r.leaving_deposits);
  a.field("near_wall_ratio", r.near_wall.ratio);
  a.field("near_wall_no_reference", r.near_wall.no_reference);
  a.field("time", r.time);
  a.field("particles", r.particles);
  a.field("exchange", r.exchange);
  a.field("particle_force", r.particle_force);
  a.field("felt_force", r.felt_force);
  a.field("felt_drag", r.felt_drag);
  a.field("removed_outlet", r.removed_outlet);
  a.field("inserted", r.inserted);
  const std::size_t n = r.time.size();
  a.expect(r.particles.size() == n && r.exchange.size() == n && r.particle_force.size() == n &&
               r.felt_force.size() == n && r.felt_drag.size() == n &&
               r.removed_outlet.size() == n && r.inserted.size() == n,
           a.group(), "histories of different lengths");
}

// ---- The component table.
using ComponentIo = void (*)(Archive&, World&);
template <class C>
void component(Archive& a, World& w) {
  a.begin(component_names[component_index<C>()]);
  io(a, w.get<C>());
}
constexpr ComponentIo component_table[] = {
    &component<ParticleState>,
    &component<ParticleProperties>,
    &component<WallForces>,
    &component<ContactForces>,
    &component<FluidForces>,
    &component<WallContacts>,
    &component<NeighbourList>,
    &component<SimClock>,
    &component<Diagnostics>,
    &component<ImpactMonitor>,
    &component<Inlet>,
    &component<ParticleCounts>,
    &component<ProbeSet>,
    &component<GasVelocity>,
    &component<GasCellVelocity>,
    &component<GasPressure>,
    &component<GasTurbulence>,
    &component<GasVolumeFraction>,
    &component<GasMomentumSource>,
    &component<GasMonitor>,
    &component<ParticleGasState>,
    &component<CouplingAccumulator>,
    &component<GasDragCoefficient>,
    &component<FrozenGasField>,
    &component<CouplingReport>,
};

void archive_world(Archive& a, World& w, bool& set_up) {
  for (ComponentIo f : component_table)
    f(a, w);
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
    write_attr(f.id, "time", world.get<SimClock>().time);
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
