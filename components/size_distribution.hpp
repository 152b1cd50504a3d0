// SPDX-License-Identifier: MIT
// The inlet's particle sizes (docs/dem.md, "Size distributions"): classes of diameters,
// each with its share of the solids mass. A listed class is one diameter (lo == hi); a
// Rosin-Rammler class spans the diameters between two quantiles of the mass distribution
// R(d) = exp(-(d / d')^n) (the mass share coarser than d), truncated to [d_min, d_max].
#pragma once
#include <cstddef>
#include <random>
#include <vector>

namespace elbow {

struct SizeDistribution {
  std::vector<double> diameter_lo, diameter_hi; // m, per class, ascending
  std::vector<double> mass_fraction;            // per class, sums to 1
  double rosin_rammler_diameter = 0;            // d', m (0: a list of diameters)
  double rosin_rammler_spread = 0;              // n, -
  std::size_t classes() const { return mass_fraction.size(); }
  bool continuous() const { return rosin_rammler_diameter > 0; }
};

// One diameter: the mono-sized inlet.
SizeDistribution single_size(double diameter);
// Listed diameters with their mass fractions, sorted by diameter (the fractions as given).
SizeDistribution listed_sizes(std::vector<double> diameters, std::vector<double> mass_fractions);
// Rosin-Rammler with d' and n truncated to [d_min, d_max], cut into `classes` classes of equal
// mass.
SizeDistribution rosin_rammler_sizes(double d_prime, double spread, double d_min, double d_max,
                                     std::size_t classes);

// The Rosin-Rammler mass share finer than d: 1 - exp(-(d / d')^n).
double rosin_rammler_finer(double d, double d_prime, double spread);
// Its inverse: the diameter with the share F finer, F in [0, 1).
double rosin_rammler_diameter_at(double finer, double d_prime, double spread);

double smallest_diameter(const SizeDistribution& s);
double largest_diameter(const SizeDistribution& s);
// A class's representative diameter: the listed one, or the class's mass median.
double class_diameter(const SizeDistribution& s, std::size_t c);
// The class a diameter belongs to: the nearest listed diameter (edges at the midpoints), or
// the Rosin-Rammler class spanning it (clamped to the first and last).
std::size_t class_of(const SizeDistribution& s, double diameter);
// The Sauter mean diameter d32 = 1 / sum(w_i / d_i) over the classes' representatives.
double sauter_mean_diameter(const SizeDistribution& s);

// The diameter of the next particle of class c: the listed one (no draw), or one drawn so
// that the mass of many such particles follows the distribution within the class (a draw of
// the mass distribution accepted with probability (d_lo / d)^3: a number distribution).
double draw_class_diameter(const SizeDistribution& s, std::size_t c, std::mt19937_64& rng);

} // namespace elbow
