// SPDX-License-Identifier: MIT
// The paper's Section 3 studies, run from the scene files with overrides.
#pragma once
#include <string>
#include <vector>

namespace elbow {

struct OverlapCase {
  double shear_modulus = 0, speed = 0;
  double max_overlap_percent = 0; // of the diameter
  bool passed_through = false;
  double restitution = 0;
};

struct OverlapStudyOptions {
  std::string scene;   // scenes/wall_impact.toml
  std::string out_dir; // CSV + PNG
  std::vector<double> shear_moduli, speeds;
  bool plot = true;
};

std::vector<OverlapCase> run_overlap_study(const OverlapStudyOptions& options);
std::string overlap_table(const std::vector<OverlapCase>& cases);

struct TimestepCase {
  double shear_modulus = 0, fraction = 0, dt = 0;
  std::vector<double> errors_percent; // after each collision pair (centre crossings)
  double max_error_percent = 0;
  std::size_t collisions = 0;
  bool escaped = false;
};

struct TimestepStudyOptions {
  std::string scene; // scenes/energy_test.toml
  std::string out_dir;
  std::vector<double> shear_moduli, fractions;
  int collisions = 500;
  double tolerance_percent = 0.05;
  bool plot = true;
};

struct TimestepStudyResult {
  std::vector<TimestepCase> cases;
  // Per shear modulus: the largest C with error < tolerance for it and all smaller C.
  std::vector<std::pair<double, double>> accepted_fraction;
  std::vector<double> accepted_dt;
};

TimestepStudyResult run_timestep_study(const TimestepStudyOptions& options);
std::string timestep_table(const TimestepStudyResult& result, const TimestepStudyOptions& options);

// Runs the matplotlib plotter for a study CSV; returns false (with a note) if unavailable.
bool plot_study(const std::string& kind, const std::string& csv, const std::string& png);

} // namespace elbow
