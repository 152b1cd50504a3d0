// SPDX-License-Identifier: MIT
// Particle snapshots in one HDF5 file with an XDMF index that ParaView opens
// (Polyvertex points with velocity, angular velocity, radius and id as point data; in a
// coupled run also the gas velocity each particle sees and the slip).
// The file is written as NAME.part and renamed on close, so an interrupted run never
// leaves a file that looks complete. Every write is checked: a failure (disk full, no
// permission) throws InputError naming the file.
#pragma once
#include "components/particles.hpp"
#include <cstdint>
#include <string>
#include <vector>

namespace elbow {

class SnapshotWriter {
public:
  SnapshotWriter(std::string dir, std::string stem, const std::string& resolved_config);
  ~SnapshotWriter();
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;

  // Snapshot of all particles, sorted by id (outputs never depend on storage order). With
  // `gas_velocity` (one row per particle: the gas each one sees, from its last gas-state
  // evaluation) also that and the slip, gas minus particle velocity.
  void write(const ParticleState& state, const ParticleProperties& props, double time,
             const Vec3Array* gas_velocity = nullptr);
  // Closes the HDF5 file, renames it into place and writes the XDMF index.
  void finish();
  // A restarted run: copies the snapshots of FILE (the run it continues) before `time` into
  // this file first, so the series reads as one run. Throws InputError if FILE is not an
  // Elbow snapshot file.
  void carry_over(const std::string& file, double time);
  std::size_t count() const { return times_.size(); }
  std::string h5_path() const { return dir_ + "/" + stem_ + ".h5"; }

private:
  // Removes the unfinished file and throws "particles.h5: WHAT (disk full?)".
  [[noreturn]] void abandon(const std::string& what);
  std::string dir_, stem_;
  std::int64_t file_ = -1;
  std::vector<double> times_;
  std::vector<std::size_t> sizes_;
  std::vector<bool> has_gas_;    // per snapshot: gas_velocity and slip written
  std::vector<bool> has_vertex_; // per snapshot: vertex (the XDMF connectivity) written
};

// Reads particles (sorted by id) from snapshot `index` (-1 = last) of an Elbow HDF5 file.
// Throws InputError naming the file and dataset if it is not a valid Elbow snapshot.
struct SnapshotData {
  std::vector<double> position, velocity, angular_velocity; // 3 per particle
  std::vector<double> radius;
  std::vector<std::uint64_t> id;
  double time = 0;
};
SnapshotData read_snapshot(const std::string& file, long index = -1);

} // namespace elbow
