// SPDX-License-Identifier: MIT
#include "engine/checkpoint.hpp"
#include "engine/params.hpp"
#include "engine/quiet_hdf5.hpp"
#include "engine/scene_keys.hpp"
#include "engine/simulation.hpp"
#include "systems/hdf5_files.hpp"
#include <array>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <hdf5.h>
#include <map>
#include <sstream>
#include <type_traits>
#include <unistd.h>

namespace elbow {
namespace {

struct Handle { // closes an HDF5 identifier with its own close function
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Handle() {
    if (id >= 0) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
};

// FNV-1a, 64 bit: a content hash that catches flipped bits and swapped datasets.
struct Fnv {
  std::uint64_t h = 1469598103934665603ULL;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i)
      h = (h ^ b[i]) * 1099511628211ULL;
  }
  void add(const std::string& s) {
    const std::uint64_t n = s.size();
    add(&n, sizeof n);
    add(s.data(), s.size());
  }
};

template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return H5T_NATIVE_UINT64;
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return H5T_NATIVE_UINT32;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return H5T_NATIVE_INT32;
  else if constexpr (std::is_same_v<T, std::uint16_t>)
    return H5T_NATIVE_UINT16;
  else if constexpr (std::is_same_v<T, std::int16_t>)
    return H5T_NATIVE_INT16;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return H5T_NATIVE_UINT8;
  else if constexpr (std::is_same_v<T, std::int8_t>)
    return H5T_NATIVE_INT8;
  else if constexpr (std::is_same_v<T, char>)
    return H5T_NATIVE_CHAR;
  else
    static_assert(!sizeof(T), "no HDF5 type for this field");
}

// The archive: one group per component, one 1-D dataset per field. The same component
// function writes (writing = true) and reads; every field also feeds the content hash, in
// the order the component function visits them.
class Archive {
public:
  Archive(hid_t file, bool writing, std::string path)
      : file_(file), writing_(writing), path_(std::move(path)) {}
  bool writing() const { return writing_; }
  std::uint64_t hash() const { return hash_.h; }

  void begin(std::string_view component) {
    group_ = "/" + std::string(component);
    if (writing_) {
      Handle g(H5Gcreate2(file_, group_.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
      if (g.id < 0) fail(group_, "cannot create group");
    } else if (H5Lexists(file_, group_.c_str(), H5P_DEFAULT) <= 0) {
      fail(group_, "missing component (file from another Elbow version?)");
    }
    hash_.add(group_);
  }

  template <class T>
  void field(const char* name, std::vector<T>& v) {
    const std::string path = group_ + "/" + name;
    hash_.add(path);
    if (writing_) {
      write(path, native_type<T>(), v.data(), v.size());
    } else {
      v.resize(extent(path));
      read(path, native_type<T>(), v.data(), v.size());
    }
    const std::uint64_t n = v.size();
    hash_.add(&n, sizeof n);
    hash_.add(v.data(), v.size() * sizeof(T));
  }
  void field(const char* name, std::vector<char>& v) { field<char>(name, v); }

  template <class T>
  requires std::is_arithmetic_v<T>
  void field(const char* name, T& x) {
    using Stored = std::conditional_t<std::is_same_v<T, bool>, std::uint8_t, T>;
    std::vector<Stored> v{Stored(x)};
    field(name, v);
    if (!writing_) {
      if (v.size() != 1) fail(group_ + "/" + name, "expected one value");
      x = T(v[0]);
    }
  }
  void field(const char* name, Vec3Array& a) {
    field((std::string(name) + ".x").c_str(), a.x);
    field((std::string(name) + ".y").c_str(), a.y);
    field((std::string(name) + ".z").c_str(), a.z);
    if (a.x.size() != a.y.size() || a.x.size() != a.z.size())
      fail(group_ + "/" + name, "components of different lengths");
  }
  template <class T, std::size_t N>
  void field(const char* name, std::array<T, N>& x) {
    std::vector<T> v(x.begin(), x.end());
    field(name, v);
    if (writing_) return;
    if (v.size() != N) fail(group_ + "/" + name, fmt::format("expected {} values", N));
    std::copy(v.begin(), v.end(), x.begin());
  }
  void field(const char* name, Vec3& x) {
    std::vector<double> v{x.x(), x.y(), x.z()};
    field(name, v);
    if (writing_) return;
    if (v.size() != 3) fail(group_ + "/" + name, "expected 3 values");
    x = Vec3(v[0], v[1], v[2]);
  }
  void field(const char* name, std::vector<Vec3>& list) {
    Vec3Array a;
    a.resize(list.size());
    for (std::size_t k = 0; k < list.size(); ++k)
      a.set(k, list[k]);
    field(name, a);
    if (writing_) return;
    list.resize(a.size());
    for (std::size_t k = 0; k < list.size(); ++k)
      list[k] = a.get(k);
  }
  void field(const char* name, std::string& s) {
    std::vector<char> v(s.begin(), s.end());
    field(name, v);
    if (!writing_) s.assign(v.begin(), v.end());
  }
  // A list of strings: their bytes one after the other and their lengths.
  void field(const char* name, std::vector<std::string>& list) {
    std::vector<char> bytes;
    std::vector<std::uint64_t> lengths;
    for (const auto& s : list)
      bytes.insert(bytes.end(), s.begin(), s.end()), lengths.push_back(s.size());
    field((std::string(name) + ".bytes").c_str(), bytes);
    field((std::string(name) + ".lengths").c_str(), lengths);
    if (writing_) return;
    list.clear();
    std::size_t at = 0;
    for (auto n : lengths) {
      if (n > bytes.size() - at) fail(group_ + "/" + name, "lengths exceed the bytes");
      list.emplace_back(bytes.data() + at, n);
      at += n;
    }
  }
  // A vector of records, one field function per member, stored as one array per member.
  template <class T, class F>
  void records(const char* name, std::vector<T>& v, F&& members) {
    std::uint64_t n = v.size();
    field((std::string(name) + ".count").c_str(), n);
    if (!writing_) {
      if (n > (std::uint64_t(1) << 32)) fail(group_ + "/" + name, "implausible record count");
      v.resize(n);
    }
    members(*this, v);
  }

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(fmt::format("{}: {}: {}", path_, where, what));
  }
  void expect(bool ok, const std::string& where, const std::string& what) const {
    if (!ok) fail(where, what);
  }
  const std::string& group() const { return group_; }

private:
  hid_t file_;
  bool writing_;
  std::string path_, group_;
  Fnv hash_;

  void write(const std::string& path, hid_t type, const void* data, std::size_t n) {
    const hsize_t dims[1] = {n};
    Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
    Handle set(
        H5Dcreate2(file_, path.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose);
    if (set.id < 0 || (n > 0 && H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
      throw InputError(fmt::format("{}: cannot write {} (disk full?)", path_, path));
  }
  std::size_t extent(const std::string& path) const {
    if (H5Lexists(file_, path.c_str(), H5P_DEFAULT) <= 0) fail(path, "missing dataset");
    Handle set(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (set.id < 0) fail(path, "cannot open dataset (corrupted file?)");
    Handle space(H5Dget_space(set.id), H5Sclose);
    hsize_t dims[1] = {0};
    if (space.id < 0 || H5Sget_simple_extent_ndims(space.id) != 1 ||
        H5Sget_simple_extent_dims(space.id, dims, nullptr) != 1)
      fail(path, "expected a 1-D dataset");
    return std::size_t(dims[0]);
  }
  void read(const std::string& path, hid_t type, void* data, std::size_t n) const {
    Handle set(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (set.id < 0 || (n > 0 && H5Dread(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
      fail(path, "cannot read (truncated or corrupted file)");
  }
};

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

// ---- Attributes of the root group.
void write_attr(hid_t f, const char* name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id, std::max<std::size_t>(1, value.size()));
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(f, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.id < 0 || H5Awrite(attr.id, type.id, value.data()) < 0)
    throw InputError(fmt::format("cannot write attribute {}", name));
}
template <class T>
void write_attr(hid_t f, const char* name, T value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(f, name, native_type<T>(), space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.id < 0 || H5Awrite(attr.id, native_type<T>(), &value) < 0)
    throw InputError(fmt::format("cannot write attribute {}", name));
}
bool read_attr(hid_t f, const char* name, std::string& out) {
  if (H5Aexists(f, name) <= 0) return false;
  Handle attr(H5Aopen(f, name, H5P_DEFAULT), H5Aclose);
  Handle type(H5Aget_type(attr.id), H5Tclose);
  if (attr.id < 0 || H5Tget_class(type.id) != H5T_STRING) return false;
  const std::size_t n = H5Tget_size(type.id);
  std::string s(n, '\0');
  if (H5Aread(attr.id, type.id, s.data()) < 0) return false;
  while (!s.empty() && s.back() == '\0')
    s.pop_back();
  out = s;
  return true;
}
template <class T>
bool read_attr(hid_t f, const char* name, T& out) {
  if (H5Aexists(f, name) <= 0) return false;
  Handle attr(H5Aopen(f, name, H5P_DEFAULT), H5Aclose);
  return attr.id >= 0 && H5Aread(attr.id, native_type<T>(), &out) >= 0;
}

std::uint64_t text_hash(const std::string& s) {
  Fnv h;
  h.add(s);
  return h.h;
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

void fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

} // namespace

std::string restart_config(const Params& params) {
  std::string out;
  for (const auto& [key, entry] : params.entries()) {
    std::string name; // "probe[2].bins" -> "probe[].bins"
    for (std::size_t i = 0; i < key.size(); ++i) {
      name += key[i];
      if (key[i] == '[')
        while (i + 1 < key.size() && key[i + 1] != ']')
          ++i;
    }
    const KeySpec* spec = find_key(name);
    if (spec && spec->restart_safe) continue;
    out += fmt::format("{} = {}\n", key, params.literal(key));
  }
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

void write_checkpoint(const Simulation& sim, const std::string& path) {
  QuietHdf5 quiet;
  const std::string part = path + ".part";
  {
    Handle f(H5Fcreate(part.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (f.id < 0) throw InputError(fmt::format("{}: cannot create restart file", path));
    // An unfinished file is removed (the previous checkpoint, if any, stays in place).
    struct Unfinished {
      Handle& f;
      const std::string& part;
      ~Unfinished() {
        if (f.id >= 0) abandon_hdf5_file(f.id, part), f.id = -1;
      }
    } unfinished{f, part};
    Archive a(f.id, true, path);
    // The archive only reads the components when writing; the World is not changed.
    World& world = const_cast<World&>(sim.world());
    bool set_up = sim.is_set_up();
    archive_world(a, world, set_up);
    const std::string& config = sim.restart_config_text();
    write_attr(f.id, "elbow_file", std::string("restart"));
    write_attr(f.id, "format_version", checkpoint_format_version);
    write_attr(f.id, "scene_file", sim.info().file);
    write_attr(f.id, "restart_config", config);
    write_attr(f.id, "overrides", sim.restart_overrides());
    write_attr(f.id, "scene_hash", text_hash(config));
    write_attr(f.id, "ticks", sim.ticks_done());
    write_attr(f.id, "time", sim.world().get<SimClock>().time);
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
  Handle f(open_for_reading(path), H5Fclose);
  return header_of(f.id, path);
}

void read_checkpoint(Simulation& sim, const Params& params, const std::string& path) {
  QuietHdf5 quiet;
  Handle f(open_for_reading(path), H5Fclose);
  const CheckpointHeader h = header_of(f.id, path);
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
    for (const auto& [key, value] : theirs)
      if (!mine.count(key))
        throw InputError(fmt::format("{}: {}: the restart file sets {} = {}, the scene does not",
                                     params.file(), key, key, value));
  }
  std::uint64_t stored = 0;
  if (!read_attr(f.id, "content_hash", stored))
    throw InputError(fmt::format("{}: no content_hash (corrupted file?)", path));
  // Read into a copy of the world, so a refused file leaves the simulation as it was.
  World world = sim.world();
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
  sim.restore(std::move(world), set_up);
}

} // namespace elbow
