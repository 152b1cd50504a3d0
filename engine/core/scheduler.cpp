// SPDX-License-Identifier: MIT
#include "engine/core/scheduler.hpp"
#include <algorithm>
#include <fmt/format.h>
#include <tbb/flow_graph.h>

namespace elbow {

struct Stage::Graph {
  tbb::flow::graph graph;
  tbb::flow::broadcast_node<tbb::flow::continue_msg> start{graph};
  std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes;
};

Stage::Stage(std::string name) : name_(std::move(name)) {}
Stage::~Stage() = default;
Stage::Stage(Stage&&) noexcept = default;
Stage& Stage::operator=(Stage&&) noexcept = default;

void Stage::add(SystemNode node) {
  nodes_.push_back(std::move(node));
}

std::vector<std::vector<std::size_t>> derive_dependencies(const std::vector<SystemNode>& nodes) {
  const std::size_t n = nodes.size();
  std::vector<std::vector<char>> direct(n, std::vector<char>(n, 0));
  std::vector<long> last_writer(std::tuple_size_v<ComponentTypes>, -1);
  std::vector<std::vector<std::size_t>> readers(std::tuple_size_v<ComponentTypes>);
  for (std::size_t k = 0; k < n; ++k) {
    for (const auto& a : nodes[k].access) {
      if (last_writer[a.component] >= 0) direct[k][std::size_t(last_writer[a.component])] = 1;
      if (a.write)
        for (auto r : readers[a.component])
          if (r != k) direct[k][r] = 1;
    }
    for (const auto& a : nodes[k].access) {
      if (a.write) {
        last_writer[a.component] = long(k);
        readers[a.component].clear();
      } else {
        readers[a.component].push_back(k);
      }
    }
  }
  // Transitive closure (nodes are in topological order), then drop implied edges.
  std::vector<std::vector<char>> reach(n, std::vector<char>(n, 0));
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t d = 0; d < k; ++d)
      if (direct[k][d]) {
        reach[k][d] = 1;
        for (std::size_t e = 0; e < d; ++e)
          reach[k][e] |= reach[d][e];
      }
  std::vector<std::vector<std::size_t>> deps(n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t d = 0; d < k; ++d) {
      if (!direct[k][d]) continue;
      bool implied = false;
      for (std::size_t m = d + 1; m < k && !implied; ++m)
        implied = direct[k][m] && reach[m][d];
      if (!implied) deps[k].push_back(d);
    }
  return deps;
}

void Stage::build(World& world, Profiler& profiler) {
  world_ = &world;
  profiler_ = &profiler;
  deps_ = derive_dependencies(nodes_);
  slots_.clear();
  for (const auto& node : nodes_)
    slots_.push_back(profiler.slot(node.name));
  graph_ = std::make_unique<Graph>();
  for (std::size_t k = 0; k < nodes_.size(); ++k)
    graph_->nodes.push_back(std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(
        graph_->graph, [this, k](const tbb::flow::continue_msg&) { run_node(k); }));
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    if (deps_[k].empty()) tbb::flow::make_edge(graph_->start, *graph_->nodes[k]);
    for (auto d : deps_[k])
      tbb::flow::make_edge(*graph_->nodes[d], *graph_->nodes[k]);
  }
}

void Stage::run_node(std::size_t k) {
  const auto t0 = ProfileClock::now();
  nodes_[k].run(*world_);
  profiler_->record(slots_[k], std::chrono::duration<double>(ProfileClock::now() - t0).count());
}

void Stage::run() {
  if (nodes_.empty()) return;
  graph_->start.try_put(tbb::flow::continue_msg());
  graph_->graph.wait_for_all();
}

void Stage::run_sequential() {
  for (std::size_t k = 0; k < nodes_.size(); ++k)
    run_node(k);
}

std::string overlap_conflict(const Stage& a, const Stage& b) {
  auto conflict = [](const Stage& writer, const Stage& other) -> std::string {
    for (const SystemNode& w : writer.nodes())
      for (const ComponentAccess& wa : w.access) {
        if (!wa.write) continue;
        for (const SystemNode& o : other.nodes())
          for (const ComponentAccess& oa : o.access)
            if (oa.component == wa.component)
              return fmt::format("{}: written by {}/{}, {} by {}/{}", component_names[wa.component],
                                 writer.name(), w.name, oa.write ? "written" : "read", other.name(),
                                 o.name);
      }
    return "";
  };
  const std::string ab = conflict(a, b);
  return ab.empty() ? conflict(b, a) : ab;
}

std::string Stage::describe() const {
  std::string out = fmt::format("stage '{}': {} systems\n", name_, nodes_.size());
  const auto deps = deps_.empty() && !nodes_.empty() ? derive_dependencies(nodes_) : deps_;
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    std::string reads, writes;
    for (const auto& a : nodes_[k].access) {
      auto& s = a.write ? writes : reads;
      s += (s.empty() ? "" : ", ") + std::string(component_names[a.component]);
    }
    std::string after;
    for (auto d : deps[k])
      after += (after.empty() ? "" : ", ") + nodes_[d].name;
    out += fmt::format("  {:>2}. {:<24} after [{}]\n      reads  {}\n      writes {}\n", k + 1,
                       nodes_[k].name, after, reads.empty() ? "-" : reads,
                       writes.empty() ? "-" : writes);
  }
  return out;
}

} // namespace elbow
