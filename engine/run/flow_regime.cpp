// SPDX-License-Identifier: MIT
#include "engine/run/flow_regime.hpp"
#include "systems/coupling/drag.hpp"
#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <numbers>

namespace elbow {
namespace {

// Thresholds, as shares of the inlet's particle rate I (particles/s): the pipe fills when its
// holdup grows faster than kGrowing I over the window, and keeps filling when the growth over
// the window's second half is at least half of that (a start-up slows down): then choking if
// a rising leg's gas is below the terminal velocity, blockage when it keeps more than
// kBlocked I and lets out less than 1 - kBlocked of what enters; a horizontal leg saltates
// when its resting layer grows faster than kLayerGrowing I or holds kLayerShare of its
// particles. In a conveying line at steady state all slopes are noise around 0 (the shipped
// H-V case: below 0.01 I).
constexpr double kGrowing = 0.1;
constexpr double kBlocked = 0.5;
constexpr double kLayerGrowing = 0.05;
constexpr double kLayerShare = 0.3;

struct Trend {
  double mean = 0, slope = 0; // per s
};

// Least-squares line through (t_k, y_k), k in [first, n).
Trend trend(const std::vector<double>& t, std::size_t first,
            const std::function<double(std::size_t)>& y) {
  Trend r;
  const std::size_t n = t.size();
  if (n < first + 2) return r;
  double st = 0, sy = 0;
  for (std::size_t k = first; k < n; ++k)
    st += t[k], sy += y(k);
  const double m = double(n - first), tm = st / m;
  r.mean = sy / m;
  double stt = 0, sty = 0;
  for (std::size_t k = first; k < n; ++k)
    stt += (t[k] - tm) * (t[k] - tm), sty += (t[k] - tm) * (y(k) - r.mean);
  r.slope = stt > 0 ? sty / stt : 0.0;
  return r;
}

} // namespace

nlohmann::json conveying_json(const World& w, double window_start,
                              std::vector<std::string>& warnings) {
  using nlohmann::json;
  const LineHoldup& h = w.get<LineHoldup>();
  const auto& pipe = w.get<Walls>().pipe;
  const Inlet& inlet = w.get<Inlet>();
  if (!pipe || !inlet.enabled || h.segments == 0 || h.time.empty()) return json();
  std::size_t first = 0;
  while (first < h.time.size() && h.time[first] < window_start - 1e-12)
    ++first;
  json out{{"window_s", json::array({window_start, h.time.back()})},
           {"samples", h.time.size() - first}};
  if (h.time.size() < first + 3) {
    out["flow_regime"] = "unknown";
    out["note"] = "too few samples in the window to judge the conveying regime";
    return out;
  }
  const std::size_t last = h.time.size() - 1, ns = h.segments;
  const double span = h.time[last] - h.time[first];
  const double in_rate = (h.inserted[last] - h.inserted[first]) / span;
  const double out_rate = (h.removed_outlet[last] - h.removed_outlet[first]) / span;
  const GasSolverSettings& gas = w.get<GasSolverSettings>();
  const CouplingSettings& coupling = w.get<CouplingSettings>();
  const Vec3 g = w.get<DemSettings>().gravity;
  const Vec3 up = g.norm() > 0 ? Vec3(-g / g.norm()) : Vec3::Zero();
  // a size distribution: the classes' terminal velocities weighted by their mass fractions
  double vt = 0;
  nlohmann::json vt_by_class = nlohmann::json::array();
  for (std::size_t c = 0; c < inlet.sizes.classes(); ++c) {
    const double v = terminal_velocity(coupling.drag_law, coupling.gas,
                                       class_diameter(inlet.sizes, c), inlet.density, g.norm());
    vt += inlet.sizes.mass_fraction[c] * v;
    vt_by_class.push_back(v);
  }
  const double U = gas.inlet_velocity;
  const ParticleCounts& counts = w.get<ParticleCounts>();
  const double particle_mass = // the mean inserted particle
      counts.inserted > 0
          ? counts.inserted_mass / double(counts.inserted)
          : inlet.density * std::numbers::pi / 6.0 * std::pow(class_diameter(inlet.sizes, 0), 3);
  const double particle_weight = // weight less buoyancy of one inlet particle, N
      particle_mass * (1.0 - coupling.gas.density / inlet.density) * g.norm();
  out["inlet_particles_per_s"] = in_rate;
  out["outlet_particles_per_s"] = out_rate;
  out["gas_velocity_m_s"] = U;
  out["terminal_velocity_m_s"] = vt;
  if (inlet.sizes.classes() > 1) out["terminal_velocity_by_class_m_s"] = vt_by_class;
  const auto held_in_pipe = [&](std::size_t k) {
    double s = 0;
    for (std::size_t j = 0; j < ns; ++j)
      s += h.held[k * ns + j];
    return s;
  };
  const Trend total = trend(h.time, first, held_in_pipe);
  // the same over the window's second half: a pipe still filling slows down, a blocked or
  // choking one does not
  std::size_t middle = first;
  while (middle < last && h.time[middle] < 0.5 * (h.time[first] + h.time[last]))
    ++middle;
  const Trend late = trend(h.time, middle, held_in_pipe);
  const bool filling = total.slope > kGrowing * in_rate;
  const bool keeps_filling = filling && late.slope > 0.5 * total.slope;
  out["particles_held"] = {{"mean", total.mean},
                           {"growth_per_s", total.slope},
                           {"growth_second_half_per_s", late.slope}};
  std::string regime = "dilute";
  auto worse = [&](const char* r) {
    // the worst found; choking before blockage: when a rising leg's gas cannot lift the
    // particles, that is why the pipe fills
    const char* order[] = {"dilute", "saltation", "blockage", "choking"};
    auto rank = [&](const std::string& x) {
      for (int i = 0; i < 4; ++i)
        if (x == order[i]) return i;
      return 0;
    };
    if (rank(r) > rank(regime)) regime = r;
  };
  json pieces = json::array();
  for (std::size_t j = 0; j < ns; ++j) {
    const PipeSegment& seg = pipe->segments[j];
    const Trend held = trend(h.time, first, [&](std::size_t k) { return h.held[k * ns + j]; });
    const Trend rest = trend(h.time, first, [&](std::size_t k) { return h.settled[k * ns + j]; });
    const bool leg = seg.kind == PipeSegmentSpec::Kind::straight;
    const double rise = leg ? seg.axis_in.dot(up) : 0.0;
    const char* orientation = !leg                   ? "bend"
                              : rise > 0.7           ? "rising"
                              : rise < -0.7          ? "falling"
                              : std::abs(rise) < 0.3 ? "horizontal"
                                                     : "inclined";
    // the solids' share of the pressure drop (docs/outputs.md, "Conveying limits"): the force
    // the particles take from the gas over the cross-section; in a leg, the part that holds
    // up their weight, and the rest (their acceleration and the wall's friction on them)
    const Trend force = trend(h.time, first, [&](std::size_t k) {
      return h.solids_force.size() > k * ns + j ? h.solids_force[k * ns + j] : 0.0;
    });
    const double area = std::numbers::pi * pipe->radius * pipe->radius;
    const double solids_dp = force.mean / area;
    const double weight_dp = leg ? held.mean * particle_weight * rise / area : 0.0;
    json p{{"piece", piece_name(*pipe, j)},        {"orientation", orientation},
           {"solids_pressure_drop_Pa", solids_dp}, {"held_mean", held.mean},
           {"held_growth_per_s", held.slope},      {"settled_mean", rest.mean},
           {"settled_growth_per_s", rest.slope},   {"finding", nullptr}};
    if (leg) {
      p["weight_support_Pa"] = weight_dp;
      p["acceleration_and_wall_friction_Pa"] = solids_dp - weight_dp;
    }
    if (std::string(orientation) == "rising" && U < vt && keeps_filling) {
      p["finding"] = "choking";
      worse("choking");
      warnings.push_back(fmt::format(
          "choking in {} (rising): the gas at {:.3g} m/s is below the particles' terminal "
          "velocity {:.3g} m/s, so it cannot lift them, and the pipe fills ({:+.0f} particles "
          "per s, {:.0f} % of the inlet rate; the leg holds {:.0f}); raise gas.inlet_velocity "
          "well above {:.3g} m/s",
          p["piece"].get<std::string>(), U, vt, total.slope, 100.0 * total.slope / in_rate,
          held.mean, vt));
    } else if (std::string(orientation) == "horizontal" &&
               (rest.slope > kLayerGrowing * in_rate ||
                (held.mean > 0 && rest.mean > kLayerShare * held.mean))) {
      p["finding"] = "saltation";
      worse("saltation");
      warnings.push_back(fmt::format(
          "saltation in {} (horizontal): {:.0f} of its {:.0f} particles rest on the wall "
          "(slower than {:.2g} m/s), growing by {:+.0f} per s; the gas at {:.3g} m/s is below "
          "the saltation velocity of this loading: raise gas.inlet_velocity",
          p["piece"].get<std::string>(), rest.mean, held.mean, h.settled_speed, rest.slope, U));
    }
    pieces.push_back(p);
  }
  if (keeps_filling && total.slope > kBlocked * in_rate && out_rate < (1.0 - kBlocked) * in_rate) {
    worse("blockage");
    warnings.push_back(fmt::format(
        "blockage: the pipe keeps {:.0f} % of the particles that enter ({:+.0f} per s, {:.0f} "
        "held on average) and lets out {:.0f} % of them; the line does not convey at this gas "
        "velocity ({:.3g} m/s) and solids rate",
        100.0 * total.slope / in_rate, total.slope, total.mean, 100.0 * out_rate / in_rate, U));
  }
  if (filling && regime == "dilute") { // filling, but slowing: the start-up, not a limit
    regime = "not steady";
    warnings.push_back(fmt::format(
        "the pipe is still filling over t = {:.3g}-{:.3g} s ({:+.0f} particles per s, {:+.0f} "
        "in the second half): no conveying limit is found, but the regime cannot be read yet; "
        "lengthen scene.duration",
        h.time[first], h.time[last], total.slope, late.slope));
  }
  out["pieces"] = pieces;
  out["flow_regime"] = regime;
  return out;
}

} // namespace elbow
