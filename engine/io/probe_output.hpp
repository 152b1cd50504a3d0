// SPDX-License-Identifier: MIT
// Probe results as CSV (DIR/probes.csv, DIR/probe_map_NAME.csv) and PNG plots.
#pragma once
#include "components/probes.hpp"
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace elbow {

// Writes the CSVs; returns a JSON digest for summary.json (per probe: station in diameters
// from the bend exit, crossings, averaging window, percentages per bin and the peak bin).
nlohmann::json write_probe_csv(const ProbeSet& probes, const std::string& dir,
                               double end_time = -1);
// One warning per probe whose averaging window never opened (t_start >= end_time).
std::vector<std::string> probe_window_warnings(const ProbeSet& probes, double end_time);
// The CSVs and, when `plot` and some window opened, the PNGs (an earlier run's PNGs are
// removed first, so none is stale); returns write_probe_csv's digest and appends every file
// written to `files`.
nlohmann::json write_probe_outputs(const ProbeSet& probes, const std::string& dir,
                                   const std::string& title, bool plot, double end_time,
                                   std::vector<std::string>& files);
// Runs the Python plot script (a data file, e.g. "scripts/plot_probes.py") as `script DIR
// TITLE`; false, with a note on stderr naming `what`, if it fails.
bool run_plot_script(const char* script, const char* what, const std::string& dir,
                     const std::string& title);
// Runs scripts/plot_probes.py on DIR; false (with a note on stderr) if it fails.
bool plot_probes(const std::string& dir, const std::string& title);

} // namespace elbow
