// SPDX-License-Identifier: MIT
// Bad input: a scene file, a command line, a restart or particle file, an output folder.
// The message is one line, "FILE:LINE: key: what is wrong"; the CLI exits with code 2.
#pragma once
#include <stdexcept>

namespace elbow {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

} // namespace elbow
