// SPDX-License-Identifier: MIT
// `elbow new pipe`: a scene for the user's own pipe from its diameter and its legs and
// bends in order, with each bend's `turn` vector worked out (perpendicular to the axis
// arriving at the bend).
#pragma once
#include <string>
#include <vector>

namespace elbow {

struct NewPipePiece {
  std::string flag;  // "--leg" or "--bend"
  std::string value; // as typed: LENGTH, or DIRECTION[:RADIUS[:ANGLE]]
};

struct NewPipeOptions {
  std::string command_line; // written into the scene's first comment
  std::string name;         // scene.name
  double diameter = 0.05;
  std::string inlet_axis = "+x";
  std::vector<NewPipePiece> pieces;
  double mass_flux = 30.0, particle_radius = 0.0015, particle_velocity = 7.0;
  std::string gas = "none";
  double gas_velocity = 15.0;
  double duration = 1.0;
  std::vector<double> probes; // stations, diameters after the last bend
  double probe_start = -1.0;  // s; < 0: with gas a third of the run, dry 0
};

// The scene text. Throws InputError naming the flag and the value as typed, e.g.
// "--bend up:0.01: bend radius 0.01 m must exceed the pipe radius 0.025 m".
std::string new_pipe_scene(const NewPipeOptions& options);

} // namespace elbow
