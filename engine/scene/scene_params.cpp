// SPDX-License-Identifier: MIT
#include "engine/scene/scene_params.hpp"
#include "engine/scene/scene_keys.hpp"
#include <type_traits>

namespace elbow {

namespace {

template <class T>
concept Section = requires {
  T::keys();
};
template <class T>
struct optional_of : std::false_type {};
template <class T>
struct optional_of<std::optional<T>> : std::true_type {
  using type = T;
};
template <class T>
struct entries_of : std::false_type {};
template <Section T>
struct entries_of<std::vector<T>> : std::true_type {
  using type = T;
};

template <class M>
constexpr KeyType key_type() {
  if constexpr (std::is_same_v<M, double>)
    return KeyType::real;
  else if constexpr (std::is_same_v<M, std::int64_t>)
    return KeyType::integer;
  else if constexpr (std::is_same_v<M, bool>)
    return KeyType::boolean;
  else if constexpr (std::is_same_v<M, std::string>)
    return KeyType::text; // text or choice: both are strings
  else if constexpr (std::is_same_v<M, Vec3>)
    return KeyType::vec3;
  else
    static_assert(!sizeof(M), "no key type for this member");
}

template <class M>
void read_value(const Params& p, const std::string& key, M& out) {
  if constexpr (optional_of<M>::value) {
    out.reset();
    if (p.has(key)) read_value(p, key, out.emplace());
  } else if constexpr (std::is_same_v<M, double>) {
    out = p.real(key);
  } else if constexpr (std::is_same_v<M, std::int64_t>) {
    out = p.integer(key);
  } else if constexpr (std::is_same_v<M, bool>) {
    out = p.boolean(key);
  } else if constexpr (std::is_same_v<M, std::string>) {
    out = p.text(key);
  } else {
    out = p.vec3(key);
  }
}

// A section's keys: `full(name)` gives the key ("dem.dt", "probe[2].station").
template <Section S, class Full>
void read_section(const Params& p, Full&& full, S& s) {
  std::apply(
      [&](const auto&... b) {
        auto one = [&](const auto& binding) {
          auto& m = s.*(binding.member);
          using M = std::remove_cvref_t<decltype(m)>;
          const std::string key = full(binding.name);
          if constexpr (Section<M>) {
            read_section(
                p, [&](std::string_view f) { return key + "." + std::string(f); }, m);
          } else if constexpr (entries_of<M>::value) {
            m.resize(p.count(key));
            for (std::size_t k = 0; k < m.size(); ++k)
              read_section(
                  p, [&](std::string_view f) { return Params::element(key, k, std::string(f)); },
                  m[k]);
          } else {
            read_value(p, key, m);
          }
        };
        (one(b), ...);
      },
      S::keys());
}

// The bound keys of a section, with "[]" for the elements of an array.
template <Section S>
void list_section(const std::string& prefix, std::vector<BoundKey>& out) {
  std::apply(
      [&](const auto&... b) {
        auto one = [&](const auto& binding) {
          using M = std::remove_cvref_t<decltype(std::declval<S&>().*(binding.member))>;
          const std::string key =
              prefix.empty() ? std::string(binding.name) : prefix + "." + std::string(binding.name);
          if constexpr (Section<M>) {
            list_section<M>(key, out);
          } else if constexpr (entries_of<M>::value) {
            out.push_back({key, KeyType::table_array, false});
            list_section<typename entries_of<M>::type>(key + "[]", out);
          } else if constexpr (optional_of<M>::value) {
            out.push_back({key, key_type<typename optional_of<M>::type>(), true});
          } else {
            out.push_back({key, key_type<M>(), false});
          }
        };
        (one(b), ...);
      },
      S::keys());
}

} // namespace

SceneParams typed_parameters(const Params& params) {
  SceneParams sp;
  read_section(
      params, [](std::string_view f) { return std::string(f); }, sp);
  return sp;
}

std::vector<BoundKey> bound_keys() {
  std::vector<BoundKey> out;
  list_section<SceneParams>("", out);
  return out;
}

} // namespace elbow
