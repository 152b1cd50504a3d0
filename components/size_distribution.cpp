// SPDX-License-Identifier: MIT
#include "components/size_distribution.hpp"
#include <algorithm>
#include <cmath>
#include <numeric>

namespace elbow {

SizeDistribution single_size(double diameter) {
  SizeDistribution s;
  s.diameter_lo = {diameter};
  s.diameter_hi = {diameter};
  s.mass_fraction = {1.0};
  return s;
}

SizeDistribution listed_sizes(std::vector<double> diameters, std::vector<double> mass_fractions) {
  std::vector<std::size_t> order(diameters.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return diameters[a] < diameters[b]; });
  SizeDistribution s;
  for (std::size_t k : order) {
    s.diameter_lo.push_back(diameters[k]);
    s.diameter_hi.push_back(diameters[k]);
    s.mass_fraction.push_back(mass_fractions[k]);
  }
  return s;
}

double rosin_rammler_finer(double d, double d_prime, double spread) {
  return -std::expm1(-std::pow(d / d_prime, spread));
}

double rosin_rammler_diameter_at(double finer, double d_prime, double spread) {
  return d_prime * std::pow(-std::log1p(-finer), 1.0 / spread);
}

SizeDistribution rosin_rammler_sizes(double d_prime, double spread, double d_min, double d_max,
                                     std::size_t classes) {
  SizeDistribution s;
  s.rosin_rammler_diameter = d_prime;
  s.rosin_rammler_spread = spread;
  const double f_lo = rosin_rammler_finer(d_min, d_prime, spread);
  const double f_hi = rosin_rammler_finer(d_max, d_prime, spread);
  double lo = d_min;
  for (std::size_t c = 0; c < classes; ++c) {
    const double hi =
        c + 1 == classes
            ? d_max
            : rosin_rammler_diameter_at(f_lo + (f_hi - f_lo) * double(c + 1) / double(classes),
                                        d_prime, spread);
    s.diameter_lo.push_back(lo);
    s.diameter_hi.push_back(hi);
    s.mass_fraction.push_back(1.0 / double(classes));
    lo = hi;
  }
  return s;
}

double smallest_diameter(const SizeDistribution& s) {
  return s.diameter_lo.front();
}
double largest_diameter(const SizeDistribution& s) {
  return s.diameter_hi.back();
}

double class_diameter(const SizeDistribution& s, std::size_t c) {
  if (!s.continuous()) return s.diameter_lo[c];
  const double n = s.rosin_rammler_spread, d = s.rosin_rammler_diameter;
  const double median = 0.5 * (rosin_rammler_finer(s.diameter_lo[c], d, n) +
                               rosin_rammler_finer(s.diameter_hi[c], d, n));
  return rosin_rammler_diameter_at(median, d, n);
}

std::size_t class_of(const SizeDistribution& s, double diameter) {
  const std::size_t n = s.classes();
  for (std::size_t c = 0; c + 1 < n; ++c) {
    const double edge =
        s.continuous() ? s.diameter_hi[c] : 0.5 * (s.diameter_lo[c] + s.diameter_lo[c + 1]);
    if (diameter < edge) return c;
  }
  return n - 1;
}

double sauter_mean_diameter(const SizeDistribution& s) {
  double inverse = 0;
  for (std::size_t c = 0; c < s.classes(); ++c)
    inverse += s.mass_fraction[c] / class_diameter(s, c);
  return 1.0 / inverse;
}

double draw_class_diameter(const SizeDistribution& s, std::size_t c, std::mt19937_64& rng) {
  const double lo = s.diameter_lo[c], hi = s.diameter_hi[c];
  if (!s.continuous() || !(hi > lo)) return lo;
  const double n = s.rosin_rammler_spread, d = s.rosin_rammler_diameter;
  const double f_lo = rosin_rammler_finer(lo, d, n), f_hi = rosin_rammler_finer(hi, d, n);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (;;) { // accepts at least (lo / hi)^3 of the draws
    const double x =
        std::clamp(rosin_rammler_diameter_at(f_lo + (f_hi - f_lo) * unit(rng), d, n), lo, hi);
    const double ratio = lo / x;
    if (unit(rng) < ratio * ratio * ratio) return x;
  }
}

} // namespace elbow
