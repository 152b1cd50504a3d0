// SPDX-License-Identifier: MIT
// Material table and the per-pair contact constants of Du et al. 2015, Table 1.
#pragma once
#include "components/fields.hpp"
#include <cstdint>
#include <string>
#include <vector>

namespace elbow {

struct Material {
  std::string name;
  double density = 0;          // kg/m^3 (unused for walls)
  double shear_modulus = 0;    // G, Pa
  double poisson = 0;          // nu
  double restitution = 1;      // e in (0, 1]
  double friction = 0;         // static friction mu_s
  double rolling_friction = 0; // mu_r
  double youngs_modulus() const { return 2.0 * (1.0 + poisson) * shear_modulus; } // Table 1
};

// The contact law of a scene (`dem.contact_model`, docs/dem.md).
enum class ContactModel : std::uint8_t { hertz_mindlin, linear_spring_dashpot };
// The law of a `dem.contact_model` value (the key table allows only these two).
inline ContactModel contact_model_named(const std::string& name) {
  return name == "linear_spring_dashpot" ? ContactModel::linear_spring_dashpot
                                         : ContactModel::hertz_mindlin;
}

// Constants of one material pair (i, j), precomputed once (Table 1 footnote).
struct PairConstants {
  ContactModel model = ContactModel::hertz_mindlin;
  double characteristic_speed = 0; // m/s: the linear law's stiffness speed (impact speed)
  double effective_youngs = 0;     // E*: 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j
  double effective_shear = 0;      // G*: 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j
  double beta = 0;                 // ln e / sqrt(ln^2 e + pi^2)
  double restitution = 1;          // mean of the two materials
  double friction = 0;             // mean of the two materials
  double rolling_friction = 0;     // mean of the two materials
};

PairConstants mix_materials(const Material& a, const Material& b);

// All materials of a scene (particle types first, then walls) and the pair table.
struct MaterialTable {
  std::vector<Material> materials;
  std::vector<PairConstants> pairs; // row-major, materials.size()^2
  std::uint16_t add(const Material& m);
  // The pair table of `model` (the linear law's stiffness at `characteristic_speed`).
  void build_pairs(ContactModel model = ContactModel::hertz_mindlin,
                   double characteristic_speed = 0);
  const PairConstants& pair(std::uint16_t a, std::uint16_t b) const {
    return pairs[std::size_t(a) * materials.size() + b];
  }
  int find(const std::string& name) const;
  static constexpr std::string_view component_name = "MaterialTable";
  static constexpr Persistence persistence = Persistence::scene;
};

} // namespace elbow
