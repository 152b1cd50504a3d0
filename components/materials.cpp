// SPDX-License-Identifier: MIT
#include "components/materials.hpp"
#include <cmath>
#include <numbers>

namespace elbow {

PairConstants mix_materials(const Material& a, const Material& b) {
  PairConstants c;
  c.effective_youngs = 1.0 / ((1.0 - a.poisson * a.poisson) / a.youngs_modulus() +
                              (1.0 - b.poisson * b.poisson) / b.youngs_modulus());
  c.effective_shear =
      1.0 / ((2.0 - a.poisson) / a.shear_modulus + (2.0 - b.poisson) / b.shear_modulus);
  c.restitution = 0.5 * (a.restitution + b.restitution);
  c.friction = 0.5 * (a.friction + b.friction);
  c.rolling_friction = 0.5 * (a.rolling_friction + b.rolling_friction);
  const double log_e = std::log(c.restitution);
  c.beta = log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
  return c;
}

std::uint16_t MaterialTable::add(const Material& m) {
  materials.push_back(m);
  return std::uint16_t(materials.size() - 1);
}

void MaterialTable::build_pairs(ContactModel model, double characteristic_speed) {
  const std::size_t n = materials.size();
  pairs.resize(n * n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      PairConstants& c = pairs[a * n + b];
      c = mix_materials(materials[a], materials[b]);
      c.model = model;
      c.characteristic_speed = characteristic_speed;
    }
}

int MaterialTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name) return int(i);
  return -1;
}

} // namespace elbow
