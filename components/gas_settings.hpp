// SPDX-License-Identifier: MIT
// Settings of the gas phase (a World component: every gas system reads it). Scene keys
// gas.* (engine/scene/scene_keys.cpp) fill it; docs/gas.md.
#pragma once
#include "components/fields.hpp"
#include "components/vec3.hpp"
#include <optional>
#include <string>
#include <string_view>

namespace elbow {

enum class GasModel { simplified, traditional }; // docs/gas.md, "Coupling models"
// laminar: molecular viscosity only; k_epsilon: standard k-epsilon with wall functions
enum class TurbulenceModel { laminar, mixing_length, k_epsilon };
enum class InletProfile { uniform, developed }; // developed: 1/7 power law

struct GasSolverSettings {
  GasModel model = GasModel::simplified;
  double density = 1.225;       // kg/m^3
  double viscosity = 1.8e-5;    // dynamic, Pa s
  double inlet_velocity = 11.9; // bulk inlet velocity, m/s
  double dt = 5e-4;             // gas time step, s
  double cell_size = 0.005;     // m
  TurbulenceModel turbulence = TurbulenceModel::mixing_length;
  InletProfile inlet_profile = InletProfile::uniform;
  // k-epsilon inlet: k = 1.5 (I U)^2, epsilon = C_mu^3/4 k^3/2 / l (docs/gas.md, "k-epsilon")
  double inlet_turbulence_intensity = 0.05; // I, -
  double inlet_length_scale = 0.0035;       // l, m (0.07 D of the 50 mm pipe)
  double tolerance = 1e-4;                  // Poisson: max |div u| h / U_ref per cell
  int max_iterations = 200;                 // Poisson PCG iterations
  int min_iterations = 1;                   // at least this many, so p follows the flow every step
  double max_substep_cfl = 0.9;             // convective sub-step CFL limit of each 1D sweep
  Vec3 gravity{0, 0, 0};                    // m/s^2 (the scene passes its gravity)
  double reference_velocity() const { return inlet_velocity > 0 ? inlet_velocity : 1.0; }
  // Both turbulence closures put the law-of-the-wall shear on the cut-cell walls.
  bool wall_functions() const { return turbulence != TurbulenceModel::laminar; }
  static constexpr std::string_view component_name = "GasSolverSettings";
  static constexpr Persistence persistence = Persistence::scene;
};

std::string to_string(GasModel m);
std::string to_string(TurbulenceModel m);
std::string to_string(InletProfile m);
// Scene-key values ("simplified" | "traditional", "mixing_length" | "k_epsilon" | "laminar",
// "uniform" | "developed"); nullopt for anything else (the scene loader reports it).
std::optional<GasModel> gas_model_from_string(std::string_view s);
std::optional<TurbulenceModel> turbulence_model_from_string(std::string_view s);
std::optional<InletProfile> inlet_profile_from_string(std::string_view s);

} // namespace elbow
