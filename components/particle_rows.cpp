// SPDX-License-Identifier: MIT
#include "components/particle_rows.hpp"

namespace elbow {
namespace {

// Calls f(column, width, fill) for every column of every component in the registry; a
// Vec3Array column is three columns.
template <class F>
void for_each_particle_column(ParticleRows rows, F&& f) {
  auto expand = [&](auto& column, auto width, auto fill) { // width: a compile-time constant
    if constexpr (std::is_same_v<std::remove_cvref_t<decltype(column)>, Vec3Array>) {
      f(column.x, width, double(fill));
      f(column.y, width, double(fill));
      f(column.z, width, double(fill));
    } else {
      f(column, width, fill);
    }
  };
  std::apply([&](auto&... component) { (for_each_column(component, expand), ...); }, rows.parts);
}

template <class T, class W, class U>
void fit(std::vector<T>& v, std::size_t rows, W width, U fill) {
  v.resize(rows * width, T(fill));
}

template <class T, class W>
void keep_rows(std::vector<T>& v, const std::vector<char>& remove, W width) {
  std::size_t out = 0;
  for (std::size_t p = 0; p < remove.size(); ++p)
    if (!remove[p]) {
      for (std::size_t k = 0; k < width; ++k)
        v[out * width + k] = v[p * width + k];
      ++out;
    }
  v.resize(out * width);
}

template <class T, class W>
void reorder_rows(std::vector<T>& v, const std::vector<std::uint32_t>& order, W width) {
  std::vector<T> out(order.size() * width);
  for (std::size_t p = 0; p < order.size(); ++p)
    for (std::size_t k = 0; k < width; ++k)
      out[p * width + k] = v[order[p] * width + k];
  v = std::move(out);
}

} // namespace

void fit_particle_rows(ParticleRows rows) {
  const std::size_t n = rows.get<ParticleState>().size();
  for_each_particle_column(rows, [&](auto& v, auto width, auto fill) { fit(v, n, width, fill); });
}

void append_particle(ParticleRows rows, std::uint64_t id, const Vec3& position,
                     const Vec3& velocity, const Vec3& angular_velocity, double radius,
                     double density, std::uint16_t material) {
  append_particle(rows.get<ParticleState>(), rows.get<ParticleProperties>(), id, position, velocity,
                  angular_velocity, radius, density, material);
  fit_particle_rows(rows);
}

void remove_particle_rows(ParticleRows rows, const std::vector<char>& remove_flag) {
  fit_particle_rows(rows);
  for_each_particle_column(rows,
                           [&](auto& v, auto width, auto) { keep_rows(v, remove_flag, width); });
  ++rows.get<ParticleProperties>().version;
}

void permute_particle_rows(ParticleRows rows, const std::vector<std::uint32_t>& order) {
  fit_particle_rows(rows);
  for_each_particle_column(rows, [&](auto& v, auto width, auto) { reorder_rows(v, order, width); });
  ++rows.get<ParticleProperties>().version;
}

} // namespace elbow
