// SPDX-License-Identifier: MIT
// The scene builder's pipe sections: the pipe from its segments, the inlet that feeds it,
// and the probe stations past its bends.
#include "engine/scene/bend_turn_check.hpp"
#include "engine/scene/inlet_sizes.hpp"
#include "engine/scene/particle_fit.hpp"
#include "engine/scene/scene_sections.hpp"
#include <fmt/format.h>
#include <numbers>

namespace elbow {

namespace {

std::vector<PipeSegmentSpec> segment_specs(const GeometrySection& geometry) {
  std::vector<PipeSegmentSpec> pieces;
  for (const SegmentEntry& e : geometry.segment) {
    PipeSegmentSpec spec;
    const bool bend = e.kind == "bend";
    spec.kind = bend ? PipeSegmentSpec::Kind::bend : PipeSegmentSpec::Kind::straight;
    if (bend) { // the keys each kind needs are checked by the scene rule segment_keys
      spec.bend_radius = *e.bend_radius;
      spec.angle = *e.angle * std::numbers::pi / 180.0;
      spec.turn = *e.turn;
    } else {
      spec.length = *e.length;
    }
    pieces.push_back(spec);
  }
  return pieces;
}

// One probe (docs/cases.md, "Probes"): a station `probe[k].station` diameters past the exit
// of bend `probe[k].bend`, with its inner -> outer direction.
Probe make_probe(const Params& p, const ProbeEntry& e, std::size_t k, const PipeSystem& pipe,
                 const std::vector<std::size_t>& bends, double diameter) {
  auto key = [&](const char* f) { return Params::element("probe", k, f); };
  const std::int64_t asked = e.bend;
  if (asked > std::int64_t(bends.size()))
    p.fail(key("bend"), fmt::format("bend {} of a pipe with {} bend(s): count them along the "
                                    "pipe from 1 (0: the last)",
                                    asked, bends.size()));
  Probe probe;
  probe.bend = asked == 0 ? int(bends.size()) : int(asked);
  probe.bends = int(bends.size());
  const PipeSegment& bend = pipe.segments[bends[std::size_t(probe.bend - 1)]];
  probe.station = e.station;
  const double s = bend.s_end + probe.station * diameter;
  if (s > pipe.total_length)
    p.fail(key("station"),
           fmt::format("{:g} D lies past the outlet ({:g} diameters after {})", probe.station,
                       (pipe.total_length - bend.s_end) / diameter,
                       probe.bends > 1 ? fmt::format("bend {}", probe.bend) : "the bend"));
  const CentrelineFrame frame = centreline_at(pipe, s);
  probe.point = frame.point;
  probe.axis = frame.tangent;
  // inner -> outer wall of that bend, across the pipe where the probe is (past a later
  // bend the direction is carried over, projected on the cross-section)
  Vec3 radial = bend.radial_out - bend.radial_out.dot(frame.tangent) * frame.tangent;
  if (radial.norm() < 0.1)
    p.fail(key("station"),
           fmt::format("{:g} D after bend {}: the pipe there runs along that bend's inner-outer "
                       "direction, so the probe has no inner and outer wall; measure it from a "
                       "later bend (probe[].bend)",
                       probe.station, probe.bend));
  probe.radial = radial.normalized();
  probe.binormal = probe.axis.cross(probe.radial);
  probe.name = e.name;
  if (probe.name.empty()) // s/D after the bend (b2sD3: after bend 2, not the last)
    probe.name = probe.bend == probe.bends ? fmt::format("sD{:g}", probe.station)
                                           : fmt::format("b{}sD{:g}", probe.bend, probe.station);
  probe.auto_start = e.t_start == auto_value; // closed until the line is steady (probe_watch)
  probe.t_start = probe.auto_start ? 1e300 : e.t_start;
  probe.t_end = e.t_end.value_or(1e300);
  probe.bins = int(e.bins);
  probe.map_bins = int(e.map_bins);
  probe.mass.assign(std::size_t(probe.bins), 0.0);
  probe.speed_mass.assign(std::size_t(probe.bins), 0.0);
  probe.axial_mass.assign(std::size_t(probe.bins), 0.0);
  probe.map_mass.assign(std::size_t(probe.map_bins) * std::size_t(probe.map_bins), 0.0);
  probe.gas_axial_sum.assign(std::size_t(probe.bins), 0.0);
  return probe;
}

} // namespace

void build_pipe(const Params& p, const SceneParams& sp, World& world, std::uint16_t wall_material) {
  const GeometrySection& geometry = sp.geometry;
  if (!geometry.diameter) return; // no pipe: no inlet, no probes (scene rules)
  try {
    world.get<Walls>().pipe =
        build_pipe(*geometry.diameter, geometry.inlet_point, geometry.inlet_axis,
                   segment_specs(geometry), wall_material);
  } catch (const PipeSpecError& e) {
    if (e.turn_not_perpendicular) p.fail(e.key, bend_turn_message(e.turn, e.axis, e.cosine));
    p.fail(p.has(e.key) ? e.key : "geometry.diameter", e.detail);
  }
}

void build_inlet(const Params& p, const SceneParams& sp, World& world,
                 std::uint16_t particle_material) {
  if (!world.get<Walls>().pipe) return;
  auto& inlet = world.get<Inlet>();
  inlet.mass_flux = sp.inlet.mass_flux;
  inlet.enabled = inlet.mass_flux > 0;
  inlet.sizes = inlet_size_distribution(sp.inlet);
  inlet.velocity = sp.inlet.velocity;
  inlet.start_time = sp.inlet.start;
  inlet.end_time = sp.inlet.end.value_or(1e300);
  inlet.material = particle_material;
  inlet.density = world.get<MaterialTable>().materials[particle_material].density;
  inlet.rng.seed(std::uint64_t(sp.scene.seed));
  const std::size_t classes = inlet.sizes.classes();
  inlet.class_mass_owed.assign(classes, 0.0);
  inlet.class_inserted_mass.assign(classes, 0.0);
  inlet.class_next_diameter.resize(classes);
  for (std::size_t c = 0; c < classes; ++c) // a single size draws nothing
    inlet.class_next_diameter[c] = draw_class_diameter(inlet.sizes, c, inlet.rng);
  const double fraction = inlet_solids_fraction(inlet.mass_flux, inlet.density, inlet.velocity);
  if (inlet.enabled && fraction > random_close_packing)
    p.fail("inlet.mass_flux",
           fmt::format(
               "{:g} kg/(m^2 s) at inlet.velocity = {:g} m/s needs a solids volume fraction of "
               "{:.3g} at the inlet face (G_s / (rho_p v)), above random close packing {:g}; "
               "the random insertion reaches {:g}, i.e. at most {:.4g} kg/(m^2 s) here: lower "
               "inlet.mass_flux or raise inlet.velocity",
               inlet.mass_flux, inlet.velocity, fraction, random_close_packing,
               random_insertion_jamming,
               random_insertion_jamming * inlet.density * inlet.velocity));
}

void build_probes(const Params& p, const SceneParams& sp, World& world) {
  const auto& pipe = world.get<Walls>().pipe;
  if (!pipe) return;
  auto& probes = world.get<ProbeSet>();
  probes.diameter = 2.0 * pipe->radius;
  probes.particle_density = sp.particle_material.density;
  std::vector<std::size_t> bends; // segment index of each bend, in pipe order
  for (std::size_t k = 0; k < pipe->segments.size(); ++k)
    if (pipe->segments[k].kind == PipeSegmentSpec::Kind::bend) bends.push_back(k);
  const Inlet& inlet = world.get<Inlet>(); // built before: its sizes split the probes' counts
  if (inlet.enabled && inlet.sizes.classes() > 1) probes.sizes = inlet.sizes;
  for (std::size_t k = 0; k < sp.probe.size(); ++k) {
    probes.probes.push_back(make_probe(p, sp.probe[k], k, *pipe, bends, probes.diameter));
    Probe& probe = probes.probes.back();
    const std::size_t split = probes.sizes.classes() * std::size_t(probe.bins);
    probe.class_mass.assign(split, 0.0);
    probe.class_axial_mass.assign(split, 0.0);
  }
  for (const Probe& probe : probes.probes)
    probes.watching = probes.watching || probe.auto_start;
  // the steady-state watch of t_start = "auto": over a span of the transit time at the
  // inlet velocity (at least 0.2 s), once the inlet has run that long
  ProbeWatch& watch = probes.watch;
  watch.inlet_start = sp.inlet.start;
  watch.span = std::max(0.2, pipe->total_length / std::max(sp.inlet.velocity, 1.0));
}

// The wall cells and the wear models' constants (docs/outputs.md, "Wall wear"): with a pipe
// and particles.
void build_wear(const SceneParams& sp, World& world, bool dem) {
  const auto& pipe = world.get<Walls>().pipe;
  if (!pipe) return;
  auto& cells = world.get<PipeWallCells>();
  cells = pipe_wall_cells(*pipe); // also the surface mesh of a gas-only run
  auto& settings = world.get<WearSettings>();
  settings.enabled = dem;
  if (!settings.enabled) return;
  settings.start = sp.wear.start;
  settings.flow_stress = sp.wear.flow_stress;
  settings.vickers_hardness = sp.wear.vickers_hardness;
  settings.oka_wear_constant = sp.wear.oka_wear_constant;
  world.get<WallWear>().resize(cells.cells());
}

} // namespace elbow
