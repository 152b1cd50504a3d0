// SPDX-License-Identifier: MIT
#include "components/particles.hpp"
#include <numbers>

namespace elbow {

void append_particle(ParticleState& state, ParticleProperties& props, std::uint64_t id,
                     const Vec3& position, const Vec3& velocity, const Vec3& angular_velocity,
                     double radius, double density, std::uint16_t material) {
  state.position.push_back(position);
  state.velocity.push_back(velocity);
  state.angular_velocity.push_back(angular_velocity);
  const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  props.radius.push_back(radius);
  props.mass.push_back(mass);
  props.inertia.push_back(0.4 * mass * radius * radius);
  props.material.push_back(material);
  props.id.push_back(id);
}

namespace {
template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v = std::move(out);
}
void permute(Vec3Array& a, const std::vector<std::uint32_t>& order) {
  permute(a.x, order);
  permute(a.y, order);
  permute(a.z, order);
}
template <class T>
void compact(std::vector<T>& v, const std::vector<char>& remove_flag) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!remove_flag[i]) v[out++] = v[i];
  v.resize(out);
}
void compact(Vec3Array& a, const std::vector<char>& remove_flag) {
  compact(a.x, remove_flag);
  compact(a.y, remove_flag);
  compact(a.z, remove_flag);
}
} // namespace

namespace {
// Every per-particle array of the two components, listed once.
template <class F>
void for_each_field(ParticleState& state, ParticleProperties& props, F&& f) {
  f(state.position);
  f(state.velocity);
  f(state.angular_velocity);
  f(props.radius);
  f(props.mass);
  f(props.inertia);
  f(props.material);
  f(props.id);
}
} // namespace

void remove_particles(ParticleState& state, ParticleProperties& props,
                      const std::vector<char>& remove_flag) {
  for_each_field(state, props, [&](auto& field) { compact(field, remove_flag); });
  ++props.version;
}

void permute_particles(ParticleState& state, ParticleProperties& props,
                       const std::vector<std::uint32_t>& order) {
  for_each_field(state, props, [&](auto& field) { permute(field, order); });
  ++props.version;
}

namespace {
// A buffer shorter than the particle count lacks the newest particles (no force yet).
void pad_forces(ForceBuffer& f, std::size_t n) {
  if (f.force.size() == 0 || f.force.size() >= n) return;
  f.force.resize(n);
  f.torque.resize(n);
}
} // namespace

void compact_forces(ForceBuffer& f, const std::vector<char>& remove_flag) {
  pad_forces(f, remove_flag.size());
  if (f.force.size() != remove_flag.size()) return;
  compact(f.force, remove_flag);
  compact(f.torque, remove_flag);
}

void permute_forces(ForceBuffer& f, const std::vector<std::uint32_t>& order) {
  pad_forces(f, order.size());
  if (f.force.size() != order.size()) return;
  permute(f.force, order);
  permute(f.torque, order);
}

} // namespace elbow
