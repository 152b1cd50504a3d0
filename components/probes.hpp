// SPDX-License-Identifier: MIT
// Cross-section probes on the outlet leg: particles crossing a plane s/D pipe diameters
// downstream of the bend exit (the paper's x/D or y/D, whichever axis the leg runs along),
// binned across the pipe from the bend's inner wall (0) to its outer wall (1).
#pragma once
#include "components/fields.hpp"
#include "components/size_distribution.hpp"
#include "components/vec3.hpp"
#include <string>
#include <vector>

namespace elbow {

struct Probe {
  std::string name;
  double station = 0;      // s/D: diameters downstream of the bend exit
  int bend = 1, bends = 1; // that bend, counted along the pipe from 1, of how many
  Vec3 point{0, 0, 0};     // plane centre on the centreline
  Vec3 axis{1, 0, 0};      // plane normal = outlet-leg direction
  Vec3 radial{0, 0, 1};    // inner -> outer wall of that bend, across the pipe here
  Vec3 binormal{0, 1, 0};  // axis x radial
  double t_start = 0, t_end = 1e300;
  bool auto_start = false; // t_start = "auto": opens when the line is steady (ProbeSet)
  int bins = 10;
  int map_bins = 0;                  // > 0: also a map_bins x map_bins cross-section map
  std::vector<double> mass;          // per bin, kg crossed
  std::vector<double> speed_mass;    // per bin, sum of m |v|
  std::vector<double> axial_mass;    // per bin, sum of m v.axis
  std::vector<double> map_mass;      // row-major [radial][binormal]
  std::vector<double> gas_axial_sum; // per bin: sum over gas samples of the gas velocity along
                                     // the axis at the bin centre on the diameter (coupled)
  double gas_samples = 0;
  std::size_t crossings = 0;      // downstream crossings (what the bins hold)
  std::size_t back_crossings = 0; // upstream crossings: backflow through the plane
  double back_mass = 0;           // kg that crossed upstream
  // with a size distribution (ProbeSet::sizes has classes > 1), row-major [class][bin]
  std::vector<double> class_mass, class_axial_mass;
  static constexpr auto fields() {
    return std::tuple{field("t_start", &Probe::t_start),
                      field("mass", &Probe::mass),
                      field("speed_mass", &Probe::speed_mass),
                      field("axial_mass", &Probe::axial_mass),
                      field("map_mass", &Probe::map_mass),
                      field("gas_axial_sum", &Probe::gas_axial_sum),
                      field("gas_samples", &Probe::gas_samples),
                      field("crossings", &Probe::crossings),
                      field("back_crossings", &Probe::back_crossings),
                      field("back_mass", &Probe::back_mass),
                      field("class_mass", &Probe::class_mass),
                      field("class_axial_mass", &Probe::class_axial_mass)};
  }
};

// The watch of t_start = "auto" (docs/outputs.md, "Probes"): every `watch_every` s the
// particles in the pipe and the inlet and outlet counts so far; the window opens at the first
// watch where, over the last `watch_span` s since the inlet started, the outlet has let out
// what the inlet put in within `steady_tolerance` and the particles in the pipe changed by no
// more than that share.
struct ProbeWatch {
  double every = 0.01, span = 0.2, tolerance = 0.05; // s, s, -
  double inlet_start = 0;                            // s
  std::vector<double> time, particles, inserted, removed_outlet;
  double opened_at = -1; // s, < 0 while closed
  static constexpr auto fields() {
    return std::tuple{field("time", &ProbeWatch::time), field("particles", &ProbeWatch::particles),
                      field("inserted", &ProbeWatch::inserted),
                      field("removed_outlet", &ProbeWatch::removed_outlet),
                      field("opened_at", &ProbeWatch::opened_at)};
  }
};

struct ProbeSet {
  double diameter = 0;
  double particle_density = 0; // kg/m^3, of the inlet's particles (solids volume fraction)
  SizeDistribution sizes;      // the inlet's: crossings also counted per class if > 1
  std::vector<Probe> probes;
  bool watching = false; // some probe has t_start = "auto"
  ProbeWatch watch;
  static constexpr std::string_view component_name = "ProbeSet";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("probes", &ProbeSet::probes), field("watch", &ProbeSet::watch)};
  }
};

} // namespace elbow
