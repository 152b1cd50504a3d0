// SPDX-License-Identifier: MIT
// Output files HDF5 could not finish (a full disk, a quota): what every writer does with
// them, so that nothing half-written stays behind and the library is left with no open
// file (a file whose close failed stays open inside HDF5, and its exit handler then
// crashes on it: docs/outputs.md, "When an output cannot be written").
#pragma once
#include <cstdio>
#include <hdf5.h>
#include <string>
#include <unistd.h>

namespace elbow {

// Removes `path` (the file `file` was created as), gives its space back (truncated through
// the open descriptor: closing must flush metadata, which needs room) and closes it.
inline void abandon_hdf5_file(hid_t file, const std::string& path) {
  std::remove(path.c_str());
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) >= 0 && handle != nullptr)
    if (::ftruncate(*static_cast<int*>(handle), 0) != 0) { // nothing more to free
    }
  H5Fclose(file);
}

} // namespace elbow
