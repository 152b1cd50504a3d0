// SPDX-License-Identifier: MIT
#include "components/contacts.hpp"

namespace elbow {
namespace {

template <class T>
void keep_rows(std::vector<T>& v, const std::vector<char>& remove, std::size_t width) {
  std::size_t out = 0;
  for (std::size_t p = 0; p < remove.size(); ++p)
    if (!remove[p]) {
      for (std::size_t k = 0; k < width; ++k) v[out * width + k] = v[p * width + k];
      ++out;
    }
  v.resize(out * width);
}

template <class T>
void reorder_rows(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::size_t width) {
  std::vector<T> out(order.size() * width);
  for (std::size_t p = 0; p < order.size(); ++p)
    for (std::size_t k = 0; k < width; ++k) out[p * width + k] = v[order[p] * width + k];
  v = std::move(out);
}

template <class F>
void for_each_column(WallContacts& c, F&& f) {
  constexpr std::size_t w = WallContacts::slots;
  f(c.wall, w);
  f(c.side, w);
  f(c.tangential.x, w);
  f(c.tangential.y, w);
  f(c.tangential.z, w);
  f(c.normal_force, w);
  f(c.max_overlap, 1);
  f(c.flags, 1);
  f(c.clearance, 1);
  f(c.clearance_origin.x, 1);
  f(c.clearance_origin.y, 1);
  f(c.clearance_origin.z, 1);
}

} // namespace

void compact_wall_contacts(WallContacts& c, const std::vector<char>& flag) {
  if (c.particles() != flag.size()) return;
  for_each_column(c, [&](auto& v, std::size_t width) { keep_rows(v, flag, width); });
}

void permute_wall_contacts(WallContacts& c, const std::vector<std::uint32_t>& order) {
  if (c.particles() != order.size()) return;
  for_each_column(c, [&](auto& v, std::size_t width) { reorder_rows(v, order, width); });
}

} // namespace elbow
