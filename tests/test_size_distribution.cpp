// SPDX-License-Identifier: MIT
// Inlet size distributions (docs/dem.md, "Size distributions"): Rosin-Rammler's closed forms
// and its equal-mass classes, and draws whose mass follows the distribution within a class.
// The insertion, time-step check, probes and restart on runs:
// tests/test_size_distribution_runs.cpp.
#include "components/size_distribution.hpp"
#include <algorithm>
#include <cmath>
#include <doctest/doctest.h>
#include <random>

using namespace elbow;

TEST_CASE("Rosin-Rammler: R(d') = 1/e, the inverse, equal-mass classes and the 1 % tails") {
  const double d = 0.0028, n = 3.5;
  // the definition: a share 1/e of the mass is coarser than d'
  CHECK(rosin_rammler_finer(d, d, n) == doctest::Approx(1.0 - std::exp(-1.0)).epsilon(1e-14));
  for (double f : {0.01, 0.25, 0.5, 0.9, 0.99})
    CHECK(rosin_rammler_finer(rosin_rammler_diameter_at(f, d, n), d, n) ==
          doctest::Approx(f).epsilon(1e-12));
  // the median: d' (ln 2)^(1/n)
  CHECK(rosin_rammler_diameter_at(0.5, d, n) ==
        doctest::Approx(d * std::pow(std::log(2.0), 1.0 / n)).epsilon(1e-12));
  const SizeDistribution s = rosin_rammler_sizes(d, n, 0.0015, 0.0045, 4);
  REQUIRE(s.classes() == 4);
  CHECK(smallest_diameter(s) == 0.0015);
  CHECK(largest_diameter(s) == 0.0045);
  const double f_lo = rosin_rammler_finer(0.0015, d, n), f_hi = rosin_rammler_finer(0.0045, d, n);
  for (std::size_t c = 0; c < 4; ++c) {
    CAPTURE(c);
    CHECK(s.mass_fraction[c] == 0.25);
    // each class holds a quarter of the truncated distribution's mass
    CHECK(rosin_rammler_finer(s.diameter_hi[c], d, n) -
              rosin_rammler_finer(s.diameter_lo[c], d, n) ==
          doctest::Approx(0.25 * (f_hi - f_lo)).epsilon(1e-10));
    if (c > 0) CHECK(s.diameter_lo[c] == s.diameter_hi[c - 1]);
    // a diameter inside the class maps back to it
    CHECK(class_of(s, class_diameter(s, c)) == c);
  }
  // listed sizes: sorted, nearest-diameter classes, d32 = 1 / sum(w / d)
  const SizeDistribution l = listed_sizes({0.0028, 0.0020, 0.0036}, {0.5, 0.2, 0.3});
  CHECK(l.diameter_lo == std::vector<double>{0.0020, 0.0028, 0.0036});
  CHECK(l.mass_fraction == std::vector<double>{0.2, 0.5, 0.3});
  CHECK(class_of(l, 0.0023) == 0);
  CHECK(class_of(l, 0.0025) == 1);
  CHECK(class_of(l, 0.0040) == 2);
  CHECK(sauter_mean_diameter(l) ==
        doctest::Approx(1.0 / (0.2 / 0.0020 + 0.5 / 0.0028 + 0.3 / 0.0036)).epsilon(1e-14));
}

TEST_CASE("Rosin-Rammler draws: the mass of many particles follows the distribution in a class") {
  // One wide class (d 1-5 mm, d' 2.8 mm, n 2): the mass share of the particles finer than the
  // class's mass median must be 1/2. Drawing the mass distribution without the (d_lo/d)^3
  // acceptance would put too many coarse particles in: 0.13 here, far outside the tolerance.
  // 40,000 draws: the share's sampling error is ~0.004, the tolerance 0.02.
  const SizeDistribution s = rosin_rammler_sizes(0.0028, 2.0, 0.001, 0.005, 1);
  const double median = class_diameter(s, 0);
  std::mt19937_64 rng(7);
  double below = 0, total = 0, smallest = 1, largest = 0;
  for (int k = 0; k < 40000; ++k) {
    const double d = draw_class_diameter(s, 0, rng);
    const double m = d * d * d;
    total += m;
    if (d < median) below += m;
    smallest = std::min(smallest, d);
    largest = std::max(largest, d);
  }
  CHECK(below / total == doctest::Approx(0.5).epsilon(0.04));
  CHECK(smallest >= 0.001);
  CHECK(largest <= 0.005);
  // a listed size draws nothing: the stream is untouched
  std::mt19937_64 a(3), b(3);
  CHECK(draw_class_diameter(listed_sizes({0.002}, {1.0}), 0, a) == 0.002);
  CHECK(a() == b());
}
