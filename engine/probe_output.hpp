// SPDX-License-Identifier: MIT
// Probe results as CSV (DIR/probes.csv, DIR/probe_map_NAME.csv) and PNG plots.
#pragma once
#include "components/probes.hpp"
#include <nlohmann/json.hpp>
#include <string>

namespace elbow {

// Writes the CSVs; returns a JSON digest for summary.json (per probe: station in diameters
// from the bend exit, crossings, averaging window, percentages per bin and the peak bin).
nlohmann::json write_probe_csv(const ProbeSet& probes, const std::string& dir);
// Runs scripts/plot_probes.py on DIR; false (with a note on stderr) if it fails.
bool plot_probes(const std::string& dir, const std::string& title);

} // namespace elbow
