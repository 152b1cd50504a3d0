// SPDX-License-Identifier: MIT
// Small vector types shared by all components and systems.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

namespace elbow {

using Vec3 = Eigen::Vector3d;

// Structure-of-arrays storage for a field of 3-vectors: x, y and z live in separate
// contiguous arrays so loops over one component vectorise.
struct Vec3Array {
  std::vector<double> x, y, z;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n, double fill = 0.0) {
    x.resize(n, fill);
    y.resize(n, fill);
    z.resize(n, fill);
  }
  void assign(std::size_t n, double fill = 0.0) {
    x.assign(n, fill);
    y.assign(n, fill);
    z.assign(n, fill);
  }
  void clear() { resize(0); }
  // Component a (0 x, 1 y, 2 z) as a raw array.
  double* component(int a) { return a == 0 ? x.data() : a == 1 ? y.data() : z.data(); }
  const double* component(int a) const { return a == 0 ? x.data() : a == 1 ? y.data() : z.data(); }
  Vec3 get(std::size_t i) const { return {x[i], y[i], z[i]}; }
  void set(std::size_t i, const Vec3& v) {
    x[i] = v.x();
    y[i] = v.y();
    z[i] = v.z();
  }
  void add(std::size_t i, const Vec3& v) {
    x[i] += v.x();
    y[i] += v.y();
    z[i] += v.z();
  }
  void push_back(const Vec3& v) {
    x.push_back(v.x());
    y.push_back(v.y());
    z.push_back(v.z());
  }
};

} // namespace elbow
