// SPDX-License-Identifier: MIT
// `elbow sweep` (docs/outputs.md, "Sweeps"): the --vary syntax, the order of the cases, and
// end to end on the gas-only H-V bend (coarse and short, so each case takes a fraction of a
// second): one process per case, the collected pressure drops in the right rows (they must
// rise with the gas velocity), the minimum, resume, and a bad key refused before anything
// runs.
#include "engine/app/sweep.hpp"
#include "engine/core/input_error.hpp"
#include "tests/support.hpp"
#include <doctest/doctest.h>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

using namespace elbow;

namespace {
bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}
} // namespace

TEST_CASE("--vary: ranges without drift, lists, and errors that name the option") {
  CHECK(parse_sweep_axis("gas.inlet_velocity=8:12:2").values ==
        std::vector<std::string>{"8", "10", "12"});
  // 0.1 + 2 x 0.1 is 0.30000000000000004 in binary: printed as the value meant
  CHECK(parse_sweep_axis("a.b=0.1:0.3:0.1").values ==
        std::vector<std::string>{"0.1", "0.2", "0.3"});
  CHECK(parse_sweep_axis("a.b=1:2:0.4").values == std::vector<std::string>{"1", "1.4", "1.8"});
  const SweepAxis list = parse_sweep_axis("gas.model=\"simplified\",\"traditional\"");
  CHECK(list.key == "gas.model");
  CHECK(list.values == std::vector<std::string>{"\"simplified\"", "\"traditional\""});
  for (const char* bad : {"gas.inlet_velocity", "=1:2:1", "a.b=1:2", "a.b=1:x:1", "a.b=2:1:1",
                          "a.b=1:2:0", "a.b=1,,2"}) {
    CAPTURE(bad);
    try {
      parse_sweep_axis(bad);
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(has(e.what(), std::string("--vary ") + bad));
    }
  }
}

TEST_CASE("sweep cases: every combination, the last key fastest") {
  const auto cases = sweep_cases({{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}});
  REQUIRE(cases.size() == 6);
  CHECK(cases[0] == std::vector<std::string>{"a=1", "b=x"});
  CHECK(cases[2] == std::vector<std::string>{"a=1", "b=z"});
  CHECK(cases[3] == std::vector<std::string>{"a=2", "b=x"});
}

TEST_CASE("elbow sweep: one run per case, pressure drops in their rows, minimum, resume") {
  const std::string out = test::temp_dir("sweep") + "/hv";
  const std::string cmd =
      fmt::format("sweep '{}' --vary gas.inlet_velocity=8:12:2 --set scene.duration=0.05 --set "
                  "gas.cell_size=0.01 --jobs 2 --threads 1 --out '{}' --no-plot",
                  test::source_path("scenes/hv_bend_gas.toml"), out);
  const auto r = test::run_elbow(cmd);
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(has(r.output, "sweep: 3 cases, 0 completed earlier; running 3 with 2 at a time"));
  const auto s = nlohmann::json::parse(test::read_file(out + "/sweep.json"));
  REQUIRE(s["cases"].size() == 3);
  double previous = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& row = s["cases"][k];
    CHECK(row["status"] == "completed");
    CHECK(row["values"]["gas.inlet_velocity"] == fmt::format("{}", 8 + 2 * k));
    // each case ran at its own velocity (the summary's line figures) ...
    CHECK(row["gas_velocity_m_s"].get<double>() == 8.0 + 2 * k);
    // ... and a gas-only pipe's pressure drop rises with it
    CHECK(row["pressure_drop_Pa"].get<double>() > previous);
    previous = row["pressure_drop_Pa"].get<double>();
  }
  REQUIRE(s["minima"].size() == 1);
  CHECK(s["minima"][0]["values"]["gas.inlet_velocity"] == "8");
  CHECK(s["minima"][0]["at_range_end"] == true);
  const std::string csv = test::read_file(out + "/sweep.csv");
  CHECK(has(csv, "case,gas.inlet_velocity,status,exit_code,pressure_drop_Pa,"));
  CHECK(has(csv, "\ngas.inlet_velocity=12,12,completed,0,"));
  // Resume: nothing reruns; a case without its summary reruns alone; a widened range runs
  // only its new values (the folders are named after the values).
  const auto again = test::run_elbow(cmd);
  CHECK(has(again.output, "sweep: 3 cases, 3 completed earlier; running 0"));
  std::filesystem::remove(out + "/gas.inlet_velocity=10/summary.json");
  const auto third = test::run_elbow(cmd);
  CHECK(has(third.output, "sweep: 3 cases, 2 completed earlier; running 1"));
  CHECK(has(third.output, "[3/3] gas.inlet_velocity=10: completed"));
  std::string wider = cmd;
  wider.replace(wider.find("8:12:2"), 6, "6:12:2");
  const auto fourth = test::run_elbow(wider);
  CHECK(has(fourth.output, "sweep: 4 cases, 3 completed earlier; running 1"));
  CHECK(has(fourth.output, "[4/4] gas.inlet_velocity=6: completed"));
}

TEST_CASE("elbow sweep: a misspelt key is refused before anything runs or is written") {
  const std::string out = test::temp_dir("sweep_bad") + "/x";
  const auto r =
      test::run_elbow(fmt::format("sweep '{}' --vary gas.inlet_velocty=8:12:2 --out '{}'",
                                  test::source_path("scenes/hv_bend_gas.toml"), out));
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "--vary gas.inlet_velocty=8: gas.inlet_velocty: unknown key (did you mean "
                      "gas.inlet_velocity?)"));
  CHECK(!std::filesystem::exists(out));
}
