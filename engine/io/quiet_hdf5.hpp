// SPDX-License-Identifier: MIT
// HDF5 prints its own error stack by default; Elbow reports one line instead. While a
// QuietHdf5 lives, HDF5's automatic error printing is off.
#pragma once
#include <hdf5.h>

namespace elbow {

struct QuietHdf5 {
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func, data); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;
};

} // namespace elbow
