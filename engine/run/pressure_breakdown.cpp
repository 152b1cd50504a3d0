// SPDX-License-Identifier: MIT
#include "engine/run/pressure_breakdown.hpp"
#include "engine/io/pressure_output.hpp"
#include <span>
#include <string>

namespace elbow {

namespace {

const nlohmann::json* conveying_piece(const nlohmann::json& conveying, const std::string& name) {
  if (!conveying.is_object() || !conveying.contains("pieces")) return nullptr;
  for (const auto& p : conveying["pieces"])
    if (p.value("piece", "") == name) return &p;
  return nullptr;
}

} // namespace

nlohmann::json pressure_breakdown_json(const nlohmann::json& loss_breakdown,
                                       const nlohmann::json& conveying, double area) {
  using nlohmann::json;
  if (!loss_breakdown.is_object() || !loss_breakdown.contains("sections") || !(area > 0))
    return json();
  const bool solids = conveying.is_object() && conveying.contains("pieces");
  json pieces = json::array();
  // the pressures of a row (engine/io/pressure_output.hpp), summed over the pieces
  const std::span<const char* const> sums(pressure_breakdown_columns.begin() +
                                              pressure_breakdown_first_pressure,
                                          pressure_breakdown_columns.end());
  json total = json::object();
  for (const char* k : sums)
    total[k] = 0.0;
  for (const auto& s : loss_breakdown["sections"]) {
    const std::string name = s.value("name", "");
    const double dp = s.value("pressure_drop_Pa", 0.0);
    // the gas's momentum balance along the flow: p_in - p_out = friction + momentum + rho g dz
    // (+ the solids' reaction, + a bend's form loss); wall shear on the gas is negative
    const double friction = -s.value("wall_shear_along_flow_N", 0.0) / area;
    const double momentum = s.value("momentum_along_flow_N", 0.0) / area;
    const double hydrostatic = s.value("hydrostatic_Pa", 0.0);
    const double gas = friction + momentum + hydrostatic;
    json row{{"piece", name},
             {"s_begin_m", s.value("s_begin_m", 0.0)},
             {"s_end_m", s.value("s_end_m", 0.0)},
             {"pressure_drop_Pa", dp},
             {"gas_Pa", gas},
             {"gas_wall_friction_Pa", friction},
             {"gas_momentum_Pa", momentum},
             {"gas_hydrostatic_Pa", hydrostatic}};
    double solids_dp = 0.0;
    if (solids) {
      const json* c = conveying_piece(conveying, name);
      solids_dp = c ? c->value("solids_pressure_drop_Pa", 0.0) : 0.0;
      row["solids_Pa"] = solids_dp;
      if (c && c->contains("weight_support_Pa")) {
        row["weight_support_Pa"] = (*c)["weight_support_Pa"];
        row["acceleration_and_wall_friction_Pa"] = (*c)["acceleration_and_wall_friction_Pa"];
      } else {
        row["weight_support_Pa"] = nullptr;
        row["acceleration_and_wall_friction_Pa"] = nullptr;
      }
    } else {
      row["solids_Pa"] = nullptr;
    }
    row["rest_Pa"] = dp - gas - solids_dp;
    for (const char* k : sums)
      if (row.contains(k) && row[k].is_number())
        total[k] = total[k].get<double>() + row[k].get<double>();
    pieces.push_back(row);
  }
  if (!solids)
    for (const char* k : {"solids_Pa", "weight_support_Pa", "acceleration_and_wall_friction_Pa"})
      total[k] = nullptr;
  return {{"pieces", pieces},
          {"total", total},
          {"includes_solids", solids},
          {"note", "gas_* from the final gas fields along the flow; solids_Pa the window mean of "
                   "the force the particles take from the gas; rest_Pa what neither explains: "
                   "a bend's form loss (its secondary flow), in a leg the balance's residual"}};
}

} // namespace elbow
