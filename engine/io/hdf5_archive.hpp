// SPDX-License-Identifier: MIT
// The HDF5 archive of the restart files (docs/design.md, "Data and state"): one group per
// component, one 1-D dataset per field. The same visit writes (writing = true) and reads,
// so the two directions cannot drift apart; every field also feeds an FNV-1a content hash,
// in visiting order, which catches flipped bits and swapped datasets.
#pragma once
#include "components/fields.hpp"
#include "components/vec3.hpp"
#include "engine/core/input_error.hpp"
#include <array>
#include <cstdint>
#include <fmt/format.h>
#include <hdf5.h>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace elbow {

struct H5Handle { // closes an HDF5 identifier with its own close function
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  H5Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~H5Handle() {
    if (id >= 0) close(id);
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
};

// FNV-1a, 64 bit: a content hash that catches flipped bits and swapped datasets.
struct Fnv {
  std::uint64_t h = 1469598103934665603ULL;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i)
      h = (h ^ b[i]) * 1099511628211ULL;
  }
  void add(const std::string& s) {
    const std::uint64_t n = s.size();
    add(&n, sizeof n);
    add(s.data(), s.size());
  }
};

template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return H5T_NATIVE_UINT64;
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return H5T_NATIVE_UINT32;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return H5T_NATIVE_INT32;
  else if constexpr (std::is_same_v<T, std::uint16_t>)
    return H5T_NATIVE_UINT16;
  else if constexpr (std::is_same_v<T, std::int16_t>)
    return H5T_NATIVE_INT16;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return H5T_NATIVE_UINT8;
  else if constexpr (std::is_same_v<T, std::int8_t>)
    return H5T_NATIVE_INT8;
  else if constexpr (std::is_same_v<T, char>)
    return H5T_NATIVE_CHAR;
  else
    static_assert(!sizeof(T), "no HDF5 type for this field");
}

class Archive {
public:
  Archive(hid_t file, bool writing, std::string path)
      : file_(file), writing_(writing), path_(std::move(path)) {}
  bool writing() const { return writing_; }
  std::uint64_t hash() const { return hash_.h; }

  void begin(std::string_view component) {
    group_ = "/" + std::string(component);
    if (writing_) {
      H5Handle g(H5Gcreate2(file_, group_.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 H5Gclose);
      if (g.id < 0) fail(group_, "cannot create group");
    } else if (H5Lexists(file_, group_.c_str(), H5P_DEFAULT) <= 0) {
      fail(group_, "missing component (file from another Elbow version?)");
    }
    hash_.add(group_);
  }

  template <class T>
  void field(const std::string& name, std::vector<T>& v) {
    const std::string path = group_ + "/" + name;
    hash_.add(path);
    const std::size_t scene_size = v.size();
    if (writing_) {
      write(path, native_type<T>(), v.data(), v.size());
    } else {
      v.resize(extent(path));
      read(path, native_type<T>(), v.data(), v.size());
      if (scene_shaped_ > 0 && v.size() != scene_size)
        fail(path, fmt::format("{} values where the scene has {}", v.size(), scene_size));
    }
    const std::uint64_t n = v.size();
    hash_.add(&n, sizeof n);
    hash_.add(v.data(), v.size() * sizeof(T));
  }
  void field(const std::string& name, std::vector<char>& v) { field<char>(name, v); }

  template <class T>
  requires std::is_arithmetic_v<T>
  void field(const std::string& name, T& x) {
    using Stored = std::conditional_t<std::is_same_v<T, bool>, std::uint8_t, T>;
    std::vector<Stored> v{Stored(x)};
    field(name, v);
    if (!writing_) {
      if (v.size() != 1) fail(group_ + "/" + name, "expected one value");
      x = T(v[0]);
    }
  }
  void field(const std::string& name, Vec3Array& a) {
    field(name + ".x", a.x);
    field(name + ".y", a.y);
    field(name + ".z", a.z);
    if (a.x.size() != a.y.size() || a.x.size() != a.z.size())
      fail(group_ + "/" + name, "components of different lengths");
  }
  template <class T, std::size_t N>
  void field(const std::string& name, std::array<T, N>& x) {
    std::vector<T> v(x.begin(), x.end());
    field(name, v);
    if (writing_) return;
    if (v.size() != N) fail(group_ + "/" + name, fmt::format("expected {} values", N));
    std::copy(v.begin(), v.end(), x.begin());
  }
  void field(const std::string& name, Vec3& x) {
    std::vector<double> v{x.x(), x.y(), x.z()};
    field(name, v);
    if (writing_) return;
    if (v.size() != 3) fail(group_ + "/" + name, "expected 3 values");
    x = Vec3(v[0], v[1], v[2]);
  }
  void field(const std::string& name, std::vector<Vec3>& list) {
    Vec3Array a;
    a.resize(list.size());
    for (std::size_t k = 0; k < list.size(); ++k)
      a.set(k, list[k]);
    field(name, a);
    if (writing_) return;
    list.resize(a.size());
    for (std::size_t k = 0; k < list.size(); ++k)
      list[k] = a.get(k);
  }
  void field(const std::string& name, std::string& s) {
    std::vector<char> v(s.begin(), s.end());
    field(name, v);
    if (!writing_) s.assign(v.begin(), v.end());
  }
  // A list of strings: their bytes one after the other and their lengths.
  void field(const std::string& name, std::vector<std::string>& list) {
    std::vector<char> bytes;
    std::vector<std::uint64_t> lengths;
    for (const auto& s : list)
      bytes.insert(bytes.end(), s.begin(), s.end()), lengths.push_back(s.size());
    field(name + ".bytes", bytes);
    field(name + ".lengths", lengths);
    if (writing_) return;
    list.clear();
    std::size_t at = 0;
    for (auto n : lengths) {
      if (n > bytes.size() - at) fail(group_ + "/" + name, "lengths exceed the bytes");
      list.emplace_back(bytes.data() + at, n);
      at += n;
    }
  }
  // A random engine: its full state as text (exact).
  void field(const std::string& name, std::mt19937_64& rng) {
    std::ostringstream os;
    os << rng;
    std::string text = os.str();
    field(name, text);
    if (writing_) return;
    std::istringstream is(text);
    is >> rng;
    expect(!is.fail(), group_ + "/" + name, "not a random-engine state");
  }
  // A struct that declares its fields (components/fields.hpp): its fields as "name.field".
  template <DeclaresFields T>
  void field(const std::string& name, T& nested) {
    for_each_field(nested,
                   [&](std::string_view f, auto& m) { field(name + "." + std::string(f), m); });
  }
  // A list of records that declare their fields. Records of plain values (numbers, strings,
  // vectors) are a history that grows: one array per field, "name.field". Records holding
  // arrays come from the scene (the probes): the file must have as many, each field
  // "name.k.field" of the scene's size.
  template <DeclaresFields T>
  void field(const std::string& name, std::vector<T>& list) {
    std::uint64_t n = list.size();
    field(name + ".count", n);
    if constexpr (plain_record<T>()) {
      if (!writing_) {
        if (n > (std::uint64_t(1) << 32)) fail(group_ + "/" + name, "implausible record count");
        list.resize(n);
      }
      std::apply([&](const auto&... d) { (column_of(name, list, d), ...); }, T::fields());
    } else {
      expect(n == list.size(), group_ + "/" + name,
             fmt::format("{} records where the scene has {}", n, list.size()));
      ++scene_shaped_;
      for (std::size_t k = 0; k < list.size(); ++k)
        field(fmt::format("{}.{}", name, k), list[k]);
      --scene_shaped_;
    }
  }

  // A component: its group, its declared fields, and its own consistency check if it has
  // one (`static std::string restored_problem(const C&)`, empty when consistent).
  template <class C>
  void component(C& c) {
    begin(C::component_name);
    for_each_field(c, [&](std::string_view f, auto& m) { field(std::string(f), m); });
    if constexpr (requires { C::restored_problem(c); })
      if (!writing_)
        if (const std::string why = C::restored_problem(c); !why.empty()) fail(group_, why);
  }

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(fmt::format("{}: {}: {}", path_, where, what));
  }
  void expect(bool ok, const std::string& where, const std::string& what) const {
    if (!ok) fail(where, what);
  }
  const std::string& group() const { return group_; }

private:
  hid_t file_;
  bool writing_;
  std::string path_, group_;
  Fnv hash_;
  int scene_shaped_ = 0; // > 0: inside records whose sizes the scene sets

  template <class T>
  static constexpr bool plain_record() {
    return std::apply(
        [](const auto&... d) {
          return (plain<std::remove_cvref_t<decltype(std::declval<T&>().*(d.member))>>() && ...);
        },
        T::fields());
  }
  template <class M>
  static constexpr bool plain() {
    return std::is_arithmetic_v<M> || std::is_same_v<M, std::string> || std::is_same_v<M, Vec3>;
  }
  // One declared field of every record, as one array.
  template <class T, class D>
  void column_of(const std::string& name, std::vector<T>& list, const D& d) {
    using M = std::remove_cvref_t<decltype(list.front().*(d.member))>;
    static_assert(!std::is_same_v<M, bool>, "store a flag as std::uint8_t");
    std::vector<M> values;
    for (const T& r : list)
      values.push_back(r.*(d.member));
    field(name + "." + std::string(d.name), values);
    if (writing_) return;
    expect(values.size() == list.size(), group_ + "/" + name + "." + std::string(d.name),
           "fields of different lengths");
    for (std::size_t k = 0; k < list.size(); ++k)
      list[k].*(d.member) = values[k];
  }

  void write(const std::string& path, hid_t type, const void* data, std::size_t n) {
    const hsize_t dims[1] = {n};
    H5Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
    H5Handle set(
        H5Dcreate2(file_, path.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose);
    if (set.id < 0 || (n > 0 && H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
      throw InputError(fmt::format("{}: cannot write {} (disk full?)", path_, path));
  }
  std::size_t extent(const std::string& path) const {
    if (H5Lexists(file_, path.c_str(), H5P_DEFAULT) <= 0) fail(path, "missing dataset");
    H5Handle set(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (set.id < 0) fail(path, "cannot open dataset (corrupted file?)");
    H5Handle space(H5Dget_space(set.id), H5Sclose);
    hsize_t dims[1] = {0};
    if (space.id < 0 || H5Sget_simple_extent_ndims(space.id) != 1 ||
        H5Sget_simple_extent_dims(space.id, dims, nullptr) != 1)
      fail(path, "expected a 1-D dataset");
    return std::size_t(dims[0]);
  }
  void read(const std::string& path, hid_t type, void* data, std::size_t n) const {
    H5Handle set(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (set.id < 0 || (n > 0 && H5Dread(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
      fail(path, "cannot read (truncated or corrupted file)");
  }
};

// ---- Attributes of the root group.
inline void write_attr(hid_t f, const char* name, const std::string& value) {
  H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id, std::max<std::size_t>(1, value.size()));
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle attr(H5Acreate2(f, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.id < 0 || H5Awrite(attr.id, type.id, value.data()) < 0)
    throw InputError(fmt::format("cannot write attribute {}", name));
}
template <class T>
void write_attr(hid_t f, const char* name, T value) {
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Handle attr(H5Acreate2(f, name, native_type<T>(), space.id, H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose);
  if (attr.id < 0 || H5Awrite(attr.id, native_type<T>(), &value) < 0)
    throw InputError(fmt::format("cannot write attribute {}", name));
}
inline bool read_attr(hid_t f, const char* name, std::string& out) {
  if (H5Aexists(f, name) <= 0) return false;
  H5Handle attr(H5Aopen(f, name, H5P_DEFAULT), H5Aclose);
  H5Handle type(H5Aget_type(attr.id), H5Tclose);
  if (attr.id < 0 || H5Tget_class(type.id) != H5T_STRING) return false;
  const std::size_t n = H5Tget_size(type.id);
  std::string s(n, '\0');
  if (H5Aread(attr.id, type.id, s.data()) < 0) return false;
  while (!s.empty() && s.back() == '\0')
    s.pop_back();
  out = s;
  return true;
}
template <class T>
bool read_attr(hid_t f, const char* name, T& out) {
  if (H5Aexists(f, name) <= 0) return false;
  H5Handle attr(H5Aopen(f, name, H5P_DEFAULT), H5Aclose);
  return attr.id >= 0 && H5Aread(attr.id, native_type<T>(), &out) >= 0;
}

inline std::uint64_t text_hash(const std::string& s) {
  Fnv h;
  h.add(s);
  return h.h;
}

} // namespace elbow
