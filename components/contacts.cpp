// SPDX-License-Identifier: MIT
#include "components/contacts.hpp"

namespace elbow {
namespace {

template <class T>
void keep(std::vector<T>& v, const std::vector<char>& remove) {
  std::size_t out = 0;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!remove[k]) v[out++] = v[k];
  v.resize(out);
}

template <class T>
void reorder_rows(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::size_t width) {
  std::vector<T> out(order.size() * width);
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t w = 0; w < width; ++w) out[k * width + w] = v[order[k] * width + w];
  v = std::move(out);
}

} // namespace

void compact_wall_contacts(WallContacts& c, const std::vector<char>& flag) {
  keep(c.tangential.x, flag);
  keep(c.tangential.y, flag);
  keep(c.tangential.z, flag);
  keep(c.overlap, flag);
  keep(c.normal_force, flag);
  keep(c.side, flag);
  keep(c.crossed, flag);
}

void permute_wall_contacts(WallContacts& c, const std::vector<std::uint32_t>& order) {
  const std::size_t w = c.wall_count;
  if (w == 0 || c.overlap.size() != order.size() * w) return;
  reorder_rows(c.tangential.x, order, w);
  reorder_rows(c.tangential.y, order, w);
  reorder_rows(c.tangential.z, order, w);
  reorder_rows(c.overlap, order, w);
  reorder_rows(c.normal_force, order, w);
  reorder_rows(c.side, order, w);
  reorder_rows(c.crossed, order, w);
}

} // namespace elbow
