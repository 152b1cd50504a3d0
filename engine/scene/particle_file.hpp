// SPDX-License-Identifier: MIT
// Initial particles from a file: CSV with a header naming x, y, z, vx, vy, vz, radius
// and optionally wx, wy, wz, id; or an Elbow HDF5 snapshot (.h5, last snapshot).
#pragma once
#include "components/vec3.hpp"
#include <cstdint>
#include <string>
#include <vector>

namespace elbow {

struct InitialParticle {
  Vec3 position, velocity, angular_velocity;
  double radius = 0;
  std::uint64_t id = 0;
  std::size_t line = 0; // CSV row's line number (0: from an HDF5 snapshot)
};

// Throws InputError "FILE:LINE: column: what is wrong" on any bad row.
std::vector<InitialParticle> read_particle_file(const std::string& path);

} // namespace elbow
