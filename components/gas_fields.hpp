// SPDX-License-Identifier: MIT
// Gas fields on the sparse MAC grid of components/fluid_grid.hpp, one component per way
// the systems use them, so the gas stage's task graph shows real dependencies. Velocities
// live on the cells' minus faces (u.x[c] on the face between c and its -x neighbour);
// everything else is cell-centred. Fluid cells [0, n_fluid) come first, ghosts after.
#pragma once
#include "components/fields.hpp"
#include "components/vec3.hpp"
#include <array>
#include <vector>

namespace elbow {

// Face-normal velocities, m/s: the solution (boundary conditions, correction write it).
struct GasVelocity {
  Vec3Array u;
  static constexpr std::string_view component_name = "GasVelocity";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() { return std::tuple{field("u", &GasVelocity::u)}; }
};

// Cell-centre velocity, m/s (mean of each cell's two faces): derived from GasVelocity for
// the turbulence model, the coupling and the output.
struct GasCellVelocity {
  Vec3Array uc;
  static constexpr std::string_view component_name = "GasCellVelocity";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() { return std::tuple{field("uc", &GasCellVelocity::uc)}; }
};

// Pressure, Pa (outlet ghosts hold the fixed value 0), and the last step's increment:
// the projection is incremental, p^{n+1} = p^n + increment.
struct GasPressure {
  std::vector<double> p;
  std::vector<double> increment;
  static constexpr std::string_view component_name = "GasPressure";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("p", &GasPressure::p), field("increment", &GasPressure::increment)};
  }
};

// Explicit acceleration of each interior/outlet face over the step, m/s^2: the previous
// pressure gradient, gravity and the particle reaction, -(grad p^n)/rho + g - S/(eps rho).
// The predictor applies half of it before convection and half after (Strang splitting).
struct GasFaceForcing {
  Vec3Array a;
  // What the face momentum equations received of S this step (docs/gas.md, "Momentum
  // sources on faces"): sum over the active faces of h^3 s_f per axis, N, and the end time of
  // the coupling interval whose reaction S holds (-1: none).
  Vec3 received = Vec3::Zero();
  double interval_end = -1;
  static constexpr std::string_view component_name = "GasFaceForcing";
  static constexpr Persistence persistence = Persistence::derived;
};

// Turbulence model state: turbulent kinematic viscosity (m^2/s) and the wall cells'
// friction velocity from the law of the wall (m/s; 0 away from the wall).
struct GasTurbulence {
  std::vector<double> nu_t;
  std::vector<double> u_tau; // wall cells: the law of the wall at the cell's own speed, m/s
  static constexpr std::string_view component_name = "GasTurbulence";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("nu_t", &GasTurbulence::nu_t), field("u_tau", &GasTurbulence::u_tau)};
  }
};

// k-epsilon model (docs/gas.md, "k-epsilon"): turbulent kinetic energy per unit mass,
// m^2/s^2, cell-centred. Empty under the other closures.
struct GasTurbulentEnergy {
  std::vector<double> k;
  static constexpr std::string_view component_name = "GasTurbulentEnergy";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() { return std::tuple{field("k", &GasTurbulentEnergy::k)}; }
};

// k-epsilon model: its dissipation rate, m^2/s^3, cell-centred. Empty under the others.
struct GasDissipationRate {
  std::vector<double> epsilon;
  static constexpr std::string_view component_name = "GasDissipationRate";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("epsilon", &GasDissipationRate::epsilon)};
  }
};

// k-epsilon model: the mean strain squared |S|^2 = 2 S_ij S_ij of each fluid cell, 1/s^2
// (production P_k = nu_t |S|^2), shared by the k and epsilon equations.
struct GasStrainRate {
  std::vector<double> s2;
  static constexpr std::string_view component_name = "GasStrainRate";
  static constexpr Persistence persistence = Persistence::derived;
};

// Gas volume fraction (traditional model), written by the coupling before a gas step;
// eps_g_prev is the value at the previous gas step (for d eps/dt in continuity).
struct GasVolumeFraction {
  std::vector<double> eps_g;
  std::vector<double> eps_g_prev;
  static constexpr std::string_view component_name = "GasVolumeFraction";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("eps_g", &GasVolumeFraction::eps_g),
                      field("eps_g_prev", &GasVolumeFraction::eps_g_prev)};
  }
};

// Particle reaction per unit volume, N/m^3 (the momentum equation carries -S), docs/gas.md,
// "Coupling models".
struct GasMomentumSource {
  Vec3Array S;
  double interval_end = -1; // s: end of the coupling interval S is the reaction of (-1: none)
  static constexpr std::string_view component_name = "GasMomentumSource";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("S", &GasMomentumSource::S),
                      field("interval_end", &GasMomentumSource::interval_end)};
  }
};

// Drag coefficient of the particles per unit volume, kg/(m^3 s): the mean over the DEM
// sub-steps of sum_p beta_p W_pc / V_c, deposited with S. The gas step treats the drag
// point-implicitly with it (docs/coupling.md): S(u) ~ S + B (u^{n+1} - u_ref).
struct GasDragCoefficient {
  std::vector<double> B;
  // The face velocity the particles saw while S and B were summed (the frozen field of
  // their interval): the point the drag is linearised about, S(u) ~ S + B (u - u_ref). With
  // coupling.overlap the gas step starts one step later than that field (docs/coupling.md).
  Vec3Array reference_u;
  static constexpr std::string_view component_name = "GasDragCoefficient";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("B", &GasDragCoefficient::B),
                      field("reference_u", &GasDragCoefficient::reference_u)};
  }
};

// Effective viscosity at each face, eps_f (nu + nu_t), m^2/s (predictor input).
struct GasFaceViscosity {
  Vec3Array nu_face;
  static constexpr std::string_view component_name = "GasFaceViscosity";
  static constexpr Persistence persistence = Persistence::derived;
};

// Advecting velocity at each face frozen at u^n: the two tangential components (each the
// mean of the four nearest faces of that axis); the normal one is GasVelocity itself.
struct GasAdvectingVelocity {
  std::array<Vec3Array, 2> tangential; // [0]: axis (a+1)%3, [1]: axis (a+2)%3 at an a-face
  static constexpr std::string_view component_name = "GasAdvectingVelocity";
  static constexpr Persistence persistence = Persistence::derived;
};

// The predicted velocity u* of the projection method and its sub-step buffer.
struct GasPredictedVelocity {
  Vec3Array u_star;
  Vec3Array scratch;
  static constexpr std::string_view component_name = "GasPredictedVelocity";
  static constexpr Persistence persistence = Persistence::derived;
};

} // namespace elbow
