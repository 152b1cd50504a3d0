// SPDX-License-Identifier: MIT
#include "components/diagnostics.hpp"

namespace elbow {

void Diagnostics::add(const TroubleEvent& e) {
  std::size_t same = 0;
  for (const auto& x : events) same += x.kind == e.kind;
  if (same < max_events_per_kind) events.push_back(e);
}

} // namespace elbow
