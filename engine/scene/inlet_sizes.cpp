// SPDX-License-Identifier: MIT
#include "engine/scene/inlet_sizes.hpp"

namespace elbow {

SizeDistribution inlet_size_distribution(const InletSection& inlet) {
  if (inlet.size_distribution == "list") {
    std::vector<double> diameters, fractions;
    for (const SizeClassEntry& e : inlet.size_class) {
      diameters.push_back(e.diameter);
      fractions.push_back(e.mass_fraction);
    }
    return listed_sizes(diameters, fractions);
  }
  if (inlet.size_distribution == "rosin_rammler") {
    const double d = *inlet.rosin_rammler_diameter, n = *inlet.rosin_rammler_spread;
    const double lo =
        inlet.min_diameter.value_or(rosin_rammler_diameter_at(rosin_rammler_default_tail, d, n));
    const double hi = inlet.max_diameter.value_or(
        rosin_rammler_diameter_at(1.0 - rosin_rammler_default_tail, d, n));
    return rosin_rammler_sizes(d, n, lo, hi, std::size_t(inlet.size_classes));
  }
  return single_size(2.0 * inlet.particle_radius);
}

} // namespace elbow
