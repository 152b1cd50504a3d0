// A file of the io layer that includes the run layer: the layer check must refuse it.
#include "engine/run/simulation.hpp"
#include "components/vec3.hpp"
