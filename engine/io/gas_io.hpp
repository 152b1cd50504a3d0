// SPDX-License-Identifier: MIT
// Gas-field output: HDF5 files plus one XDMF file (temporal collection) that ParaView
// opens on the real cell geometry. The grid (fluid cells as hexahedra with shared corner
// nodes) is written once to DIR/STEM_grid.h5; each snapshot DIR/STEM_NNNNN.h5 holds the
// cell fields; DIR/STEM.xdmf is rewritten after every snapshot so it is always complete.
#pragma once
#include "components/fluid_grid.hpp"
#include "components/gas_fields.hpp"
#include "engine/core/world.hpp"
#include <stdexcept>
#include <string>
#include <vector>

namespace elbow {

// A gas output file that cannot be written or read back ("FILE: what went wrong"); the
// unfinished file is removed first.
struct GasOutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What has been written so far (the caller keeps it between snapshots).
struct FluidOutputSeries {
  std::string dir = ".";
  std::string stem = "gas";
  bool grid_written = false;
  std::size_t n_nodes = 0;
  std::vector<double> times;
  std::vector<std::string> files; // snapshot file names (relative to dir)
};

// The fields the gas output writes, as views into the world.
struct GasOutputFields {
  const GasCellVelocity& centre;
  const GasPressure& pressure;
  const GasTurbulence& turbulence;
  const GasVolumeFraction& volume_fraction;
  const GasMomentumSource& source;
  const GasTurbulentEnergy& energy;      // empty unless k-epsilon
  const GasDissipationRate& dissipation; // empty unless k-epsilon
};
inline GasOutputFields gas_output_fields(const World& w) {
  return {w.get<GasCellVelocity>(),   w.get<GasPressure>(),       w.get<GasTurbulence>(),
          w.get<GasVolumeFraction>(), w.get<GasMomentumSource>(), w.get<GasTurbulentEnergy>(),
          w.get<GasDissipationRate>()};
}

// Cell fields written per fluid cell (ghosts excluded):
//   velocity (cell-centre average of the face velocities, m/s, N x 3), pressure (Pa),
//   nu_t (m^2/s), u_tau (m/s), eps_g, S (N/m^3, N x 3), and under k-epsilon k (m^2/s^2)
//   and epsilon (m^2/s^3); once, in the grid file: nodes,
//   topology (N x 8, VTK hexahedron order), ijk (dense index), volume_fraction,
//   wall_distance (m).
// Throws GasOutputError when a file cannot be written (each file is written as FILE.part
// and renamed into place when complete).
void write_fluid_output(const FluidGrid& grid, const GasOutputFields& fields, double time,
                        FluidOutputSeries& series);

// Continues the series already in series.dir (a restarted run): its grid file and the
// snapshots before `time` are taken over (as the particle series), so the next snapshot gets
// the next number and the XDMF lists them all. Throws GasOutputError when the files cannot be read.
void resume_fluid_output(FluidOutputSeries& series, double time);

} // namespace elbow
