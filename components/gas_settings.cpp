// SPDX-License-Identifier: MIT
#include "components/gas_settings.hpp"

namespace elbow {

std::string to_string(GasModel m) {
  return m == GasModel::simplified ? "simplified" : "traditional";
}
std::string to_string(TurbulenceModel m) {
  switch (m) {
  case TurbulenceModel::laminar:
    return "laminar";
  case TurbulenceModel::mixing_length:
    return "mixing_length";
  case TurbulenceModel::k_epsilon:
    return "k_epsilon";
  }
  return "mixing_length";
}
std::string to_string(InletProfile m) {
  return m == InletProfile::uniform ? "uniform" : "developed";
}
std::optional<GasModel> gas_model_from_string(std::string_view s) {
  if (s == "simplified") return GasModel::simplified;
  if (s == "traditional") return GasModel::traditional;
  return std::nullopt;
}
std::optional<TurbulenceModel> turbulence_model_from_string(std::string_view s) {
  if (s == "mixing_length") return TurbulenceModel::mixing_length;
  if (s == "laminar") return TurbulenceModel::laminar;
  if (s == "k_epsilon") return TurbulenceModel::k_epsilon;
  return std::nullopt;
}
std::optional<InletProfile> inlet_profile_from_string(std::string_view s) {
  if (s == "uniform") return InletProfile::uniform;
  if (s == "developed") return InletProfile::developed;
  return std::nullopt;
}

} // namespace elbow
