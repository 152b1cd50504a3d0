// SPDX-License-Identifier: MIT
// `elbow sweep` (docs/outputs.md, "Sweeps"): a scene run over the combinations of the values
// of one or more keys, each case its own `elbow run` process, N at a time, resumable; the
// results collected into sweep.csv and the state diagram (pressure drop per metre against
// the first key, with its minimum).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace elbow {

// One varied key and its values as TOML text, from "key=start:stop:step" (start, start +
// step, ... up to stop within a millionth of a step) or "key=v1,v2,...". Throws InputError
// naming the --vary option.
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};
SweepAxis parse_sweep_axis(const std::string& text);

// Every combination, the last axis varying fastest; each as its --set overrides.
std::vector<std::vector<std::string>> sweep_cases(const std::vector<SweepAxis>& axes);

struct SweepOptions {
  std::string scene, out_dir, binary; // binary: the elbow to run each case with
  std::vector<SweepAxis> axes;
  std::vector<std::string> common; // --set for every case
  int jobs = 1, threads = 1;
  bool plot = true;
};

// Runs the cases not completed earlier (a case folder, named after the case's values, whose
// summary.json says completed with the same overrides is kept), prints a line per case as it ends,
// writes DIR/sweep.csv, DIR/sweep.json and DIR/sweep.png; returns the summary (sweep.json).
nlohmann::json run_sweep(const SweepOptions& options);

} // namespace elbow
