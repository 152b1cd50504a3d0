// SPDX-License-Identifier: MIT
// Builds a oneTBB flow graph from systems whose access is read off their signatures
// (docs/design.md, "Access sets and the derived graph"):
// a `const T&` parameter reads component T, a `T&` parameter writes it, and a
// ComponentRefs<Ts...> parameter (e.g. ParticleRows) writes each of Ts. A node depends
// on the last writer of everything it touches and, if it writes, on the readers since.
#pragma once
#include "components/particle_rows.hpp"
#include "engine/core/profiler.hpp"
#include "engine/core/world.hpp"
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace elbow {

struct ComponentAccess {
  std::size_t component; // index into ComponentTypes
  bool write;
};

struct SystemNode {
  std::string name;
  std::vector<ComponentAccess> access;
  std::function<void(World&)> run;
};

namespace detail {
// One parameter: a component by reference...
template <class A>
struct parameter {
  static_assert(std::is_lvalue_reference_v<A>,
                "systems take components by reference (or a ComponentRefs bundle by value)");
  using T = std::remove_cvref_t<A>;
  static void access(std::vector<ComponentAccess>& out) {
    out.push_back({component_index<T>(), !std::is_const_v<std::remove_reference_t<A>>});
  }
  static A fetch(World& w) { return w.get<T>(); }
};
// ... or a bundle of components, each written.
template <class... Ts>
struct parameter<ComponentRefs<Ts...>> {
  static void access(std::vector<ComponentAccess>& out) {
    (out.push_back({component_index<Ts>(), true}), ...);
  }
  static ComponentRefs<Ts...> fetch(World& w) { return ComponentRefs<Ts...>::from(w); }
};

template <class F>
struct signature;
template <class... Args>
struct signature<void (*)(Args...)> {
  static std::vector<ComponentAccess> access() {
    std::vector<ComponentAccess> out;
    (parameter<Args>::access(out), ...);
    return out;
  }
  template <auto Fn>
  static void call(World& w) {
    Fn(parameter<Args>::fetch(w)...);
  }
};
} // namespace detail

// A node for the free function Fn; its access is derived from Fn's parameter types.
template <auto Fn>
SystemNode system_node(std::string name) {
  using sig = detail::signature<decltype(Fn)>;
  return SystemNode{std::move(name), sig::access(), &sig::template call<Fn>};
}

// How a stage runs its nodes (`elbow run --schedule ordered|graph`): in declared order (a
// topological order of the derived graph), each system parallel inside, or as the oneTBB
// flow graph, independent nodes concurrently. Same results either way.
enum class StageOrder { declared, graph };

// One stage (e.g. the DEM step): systems in declared order, run as a flow graph.
class Stage {
public:
  explicit Stage(std::string name);
  ~Stage();
  Stage(Stage&&) noexcept;
  Stage& operator=(Stage&&) noexcept;

  void add(SystemNode node);
  // Derives the dependencies and builds the flow graph bound to `world` and `profiler`.
  void build(World& world, Profiler& profiler);
  // Runs the graph once (concurrent where the edges allow) and waits.
  void run();
  // Runs the nodes one after another in declared order (same results, no task overhead).
  void run_sequential();
  void run(StageOrder order) { order == StageOrder::graph ? run() : run_sequential(); }

  const std::string& name() const { return name_; }
  const std::vector<SystemNode>& nodes() const { return nodes_; }
  // For node k, the nodes it waits for directly (transitively implied ones removed).
  const std::vector<std::vector<std::size_t>>& dependencies() const { return deps_; }
  std::string describe() const;

private:
  struct Graph;
  std::string name_;
  std::vector<SystemNode> nodes_;
  std::vector<std::vector<std::size_t>> deps_;
  std::vector<std::size_t> slots_;
  World* world_ = nullptr;
  Profiler* profiler_ = nullptr;
  std::unique_ptr<Graph> graph_;
  void run_node(std::size_t k);
};

// The schedule's check (docs/design.md, "The schedule"): two stages may run at the same
// time when neither writes a component the other reads or writes. Returns the first
// conflict, "GasVelocity: written by gas_step/gas_correction, read by dem_step/...", or
// empty when they may overlap.
std::string overlap_conflict(const Stage& a, const Stage& b);

// Pure dependency derivation, exposed for tests.
std::vector<std::vector<std::size_t>> derive_dependencies(const std::vector<SystemNode>& nodes);

} // namespace elbow
