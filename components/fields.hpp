// SPDX-License-Identifier: MIT
// Each component declares its fields once, beside its struct (docs/design.md, "Data and
// state"): its name, what happens to it on restart, and the fields a restart file stores,
// the per-particle ones among them as columns with their width and the value of a new
// particle's row. The registry (engine/core/world.hpp), the restart files
// (engine/io/checkpoint.cpp), the per-particle bookkeeping (components/particle_rows.hpp) and
// the particle snapshots (engine/io/snapshot_writer.cpp) all read these declarations, so a
// new per-particle field is one line in its component.
//
//   struct ParticleState {
//     Vec3Array position, velocity;
//     static constexpr std::string_view component_name = "ParticleState";
//     static constexpr Persistence persistence = Persistence::state;
//     static constexpr auto fields() {
//       return std::tuple{column("position", &ParticleState::position, 1, 0.0, in_snapshots),
//                         column("velocity", &ParticleState::velocity, 1, 0.0, in_snapshots)};
//     }
//   };
#pragma once
#include <cstddef>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

namespace elbow {

// What a restart does with a component.
enum class Persistence {
  state,   // evolves during a run: its declared fields are written and read back
  scene,   // built from the scene (whose keys the restart file hashes), constant in a run
  derived, // recomputed from the state every step or refresh (scratch, reports, caches)
};

// A field a restart file stores: a member and its dataset name.
template <class C, class M>
struct Field {
  std::string_view name;
  M C::*member;
};

inline constexpr bool in_snapshots = true;

// A per-particle column: `width` entries per particle, `fresh` in a new particle's row;
// `snapshot`: also written in each particle snapshot (particles.h5).
template <class C, class M, class D>
struct Column {
  std::string_view name;
  M C::*member;
  std::size_t width;
  D fresh;
  bool snapshot = false;
};

template <class C, class M>
constexpr Field<C, M> field(std::string_view name, M C::*member) {
  return {name, member};
}
template <class C, class M, class D>
constexpr Column<C, M, D> column(std::string_view name, M C::*member, std::size_t width, D fresh,
                                 bool snapshot = false) {
  return {name, member, width, fresh, snapshot};
}

template <class T>
concept DeclaresFields = requires {
  std::remove_cvref_t<T>::fields();
};
template <class T>
concept DeclaresPersistence = requires {
  { T::component_name } -> std::convertible_to<std::string_view>;
  { T::persistence } -> std::convertible_to<Persistence>;
};

template <class F>
struct is_column : std::false_type {};
template <class C, class M, class D>
struct is_column<Column<C, M, D>> : std::true_type {};

// f(name, member) for every declared field of `c`, columns included, in declared order.
template <DeclaresFields T, class F>
void for_each_field(T& c, F&& f) {
  std::apply([&](const auto&... d) { (f(d.name, c.*(d.member)), ...); },
             std::remove_cvref_t<T>::fields());
}

// f(member, width, fresh) for every declared column of `c`, in declared order. The width
// comes as a std::integral_constant, so the row loops it drives are compiled for it.
template <DeclaresFields T, class F>
void for_each_column(T& c, F&& f) {
  using U = std::remove_cvref_t<T>;
  static constexpr auto declared = U::fields();
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    auto one = [&]<std::size_t K>(std::integral_constant<std::size_t, K>) {
      constexpr const auto& x = std::get<K>(declared);
      if constexpr (is_column<std::remove_cvref_t<decltype(x)>>::value)
        f(c.*(x.member), std::integral_constant<std::size_t, x.width>{}, x.fresh);
    };
    (one(std::integral_constant<std::size_t, I>{}), ...);
  }
  (std::make_index_sequence<std::tuple_size_v<std::remove_cvref_t<decltype(declared)>>>{});
}

// f(name, member) for every column of `c` declared in_snapshots, in declared order.
template <DeclaresFields T, class F>
void for_each_snapshot_column(T& c, F&& f) {
  std::apply(
      [&](const auto&... d) {
        auto one = [&](const auto& x) {
          if constexpr (is_column<std::remove_cvref_t<decltype(x)>>::value)
            if (x.snapshot) f(x.name, c.*(x.member));
        };
        (one(d), ...);
      },
      std::remove_cvref_t<T>::fields());
}

} // namespace elbow
