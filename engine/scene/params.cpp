// SPDX-License-Identifier: MIT
#include "engine/scene/params.hpp"
#include "engine/scene/scene_keys.hpp"
#include "engine/scene/suggest.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>
#include <toml++/toml.h>

namespace elbow {

namespace {

// The index of "name[N]" in an override key (the "[N]" part): decimal digits only, as in
// `--set probe[0].t_start=0.2` (the first [[probe]] table). The keys reference writes
// `probe[].t_start` for "each table"; an override names one.
// `at`: where "name[...]" starts in the key.
std::size_t table_index(const std::string& origin, const std::string& key, std::size_t at,
                        const std::string& array_name, const std::string& brackets) {
  const std::string form = fmt::format("{}{}[0]{}", key.substr(0, at), array_name,
                                       key.substr(at + array_name.size() + brackets.size()));
  const std::string digits =
      brackets.size() >= 2 && brackets.back() == ']' ? brackets.substr(1, brackets.size() - 2) : "";
  const bool decimal =
      !digits.empty() && digits.size() <= 6 &&
      std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!decimal)
    throw InputError(
        fmt::format("{}: {}: name one [[{}]] table by its number from 0, as {} (the first table)",
                    origin, key, array_name, form));
  return std::size_t(std::stoul(digits));
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}
} // namespace

struct ParamsBuilder {
  Params& out;
  std::map<std::string, std::string> override_origin; // full key -> "--set ..."
  std::map<std::string, std::string> element_where;   // "particle[2]" -> "file:line"

  std::string where(const std::string& key, const toml::node& node) const {
    if (auto it = override_origin.find(key); it != override_origin.end()) return it->second;
    return fmt::format("{}:{}", out.file_, node.source().begin.line);
  }
  [[noreturn]] void fail(const std::string& location, const std::string& key,
                         const std::string& message) const {
    throw InputError(fmt::format("{}: {}: {}", location, key, message));
  }

  static std::string spec_name(const std::string& key) {
    // "particle[3].radius" -> "particle[].radius"
    std::string s;
    for (std::size_t i = 0; i < key.size(); ++i) {
      s += key[i];
      if (key[i] == '[') {
        while (i + 1 < key.size() && key[i + 1] != ']')
          ++i;
      }
    }
    return s;
  }

  static std::string suggestion(const std::string& name) {
    std::vector<std::string_view> names;
    for (const auto& k : scene_keys())
      names.push_back(k.name);
    const std::string best = nearest_name(name, names);
    return best.empty() ? "" : fmt::format(" (did you mean {}?)", best);
  }

  // Sections ("inlet", "geometry.segment") that scene keys live in, for a misspelt [table].
  static std::string section_suggestion(const std::string& name) {
    std::vector<std::string> sections;
    for (const auto& k : scene_keys()) {
      std::string n(k.name);
      if (k.type == KeyType::table_array) sections.push_back(n);
      for (auto dot = n.find('.'); dot != std::string::npos; dot = n.find('.', dot + 1)) {
        std::string s = n.substr(0, dot);
        if (s.size() > 2 && s.substr(s.size() - 2) == "[]") s.resize(s.size() - 2);
        if (std::find(sections.begin(), sections.end(), s) == sections.end()) sections.push_back(s);
      }
    }
    const std::string best = nearest_name(name, sections);
    if (best.empty()) return "";
    const KeySpec* spec = find_key(best);
    const bool array = spec && spec->type == KeyType::table_array;
    return fmt::format(" (did you mean [{}{}{}]?)", array ? "[" : "", best, array ? "]" : "");
  }

  static bool is_prefix_of_some_key(const std::string& prefix) {
    const std::string p = prefix + ".";
    for (const auto& k : scene_keys())
      if (k.name.substr(0, p.size()) == p) return true;
    return false;
  }

  ParamValue convert(const KeySpec& spec, const toml::node& node, const std::string& key,
                     const std::string& loc) const {
    auto number = [&](const toml::node& n, const std::string& what) -> double {
      if (auto i = n.as_integer()) return double(i->get());
      if (auto f = n.as_floating_point()) {
        const double v = f->get();
        if (!std::isfinite(v)) fail(loc, key, fmt::format("{} must be finite", what));
        return v;
      }
      fail(loc, key, fmt::format("expected a number, got {}", node_type(n)));
    };
    switch (spec.type) {
    case KeyType::real: {
      if (spec.takes_auto && node.as_string()) {
        if (node.as_string()->get() == "auto") return auto_value;
        fail(loc, key,
             fmt::format("expected a number or \"auto\", got \"{}\"", node.as_string()->get()));
      }
      const double v = number(node, "value");
      check_range(spec, v, key, loc);
      return v;
    }
    case KeyType::integer: {
      auto i = node.as_integer();
      if (!i) fail(loc, key, fmt::format("expected an integer, got {}", node_type(node)));
      check_range(spec, double(i->get()), key, loc);
      return std::int64_t(i->get());
    }
    case KeyType::boolean: {
      auto b = node.as_boolean();
      if (!b) fail(loc, key, fmt::format("expected true or false, got {}", node_type(node)));
      return b->get();
    }
    case KeyType::text:
    case KeyType::choice: {
      auto s = node.as_string();
      if (!s) fail(loc, key, fmt::format("expected a string, got {}", node_type(node)));
      std::string v = s->get();
      if (spec.type == KeyType::choice) {
        bool ok = false;
        std::string_view rest = spec.choices;
        while (!rest.empty()) {
          const auto bar = rest.find('|');
          if (rest.substr(0, bar) == v) ok = true;
          rest = bar == std::string_view::npos ? std::string_view{} : rest.substr(bar + 1);
        }
        if (!ok) fail(loc, key, fmt::format("'{}' is not one of {}", v, spec.choices));
      }
      return v;
    }
    case KeyType::vec3: {
      auto a = node.as_array();
      if (!a || a->size() != 3)
        fail(loc, key, fmt::format("expected an array of 3 numbers, got {}", node_type(node)));
      Vec3 v;
      for (int c = 0; c < 3; ++c)
        v[c] = number(*a->get(std::size_t(c)), "component");
      if (spec.nonzero && v.norm() == 0.0) fail(loc, key, "must not be the zero vector");
      return v;
    }
    case KeyType::table_array:
      break;
    }
    fail(loc, key, "internal: unexpected key type");
  }

  static std::string node_type(const toml::node& n) {
    if (n.is_array() && n.as_array()) return fmt::format("an array of {}", n.as_array()->size());
    switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
    }
  }

  void check_range(const KeySpec& spec, double v, const std::string& key,
                   const std::string& loc) const {
    const bool below = spec.min_exclusive ? !(v > spec.min) : !(v >= spec.min);
    const bool above = spec.max_exclusive ? !(v < spec.max) : !(v <= spec.max);
    if (below || above)
      fail(loc, key, fmt::format("{:g} is out of range: must be {}", v, describe_range(spec)));
  }

  void walk(const toml::table& table, const std::string& prefix) {
    for (auto&& [k, node] : table) {
      const std::string key =
          prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      const std::string name = spec_name(key);
      const KeySpec* spec = find_key(name);
      const std::string loc = where(key, node);
      if (spec && spec->type == KeyType::table_array) {
        auto arr = node.as_array();
        if (!arr || !arr->is_array_of_tables())
          fail(loc, key, fmt::format("expected [[{}]] tables, got {}", key, node_type(node)));
        out.array_counts_[key] = arr->size();
        for (std::size_t i = 0; i < arr->size(); ++i) {
          const std::string element = fmt::format("{}[{}]", key, i);
          element_where[element] = where(element, *arr->get(i));
          walk(*arr->get(i)->as_table(), element);
        }
        continue;
      }
      if (spec) {
        out.entries_[key] = ParamEntry{convert(*spec, node, key, loc), loc, true};
        continue;
      }
      if (node.is_table() && is_prefix_of_some_key(name)) {
        walk(*node.as_table(), key);
        continue;
      }
      if (node.is_table() || (node.is_array() && node.as_array()->is_array_of_tables())) {
        const bool array = node.is_array();
        fail(loc, key,
             fmt::format("unknown section {}{}{}{}", array ? "[[" : "[", key, array ? "]]" : "]",
                         section_suggestion(name)));
      }
      fail(loc, key, "unknown key" + suggestion(name));
    }
  }

  void fill_defaults(const std::string& element_prefix, const std::string& spec_prefix) {
    for (const auto& spec : scene_keys()) {
      const std::string name(spec.name);
      if (spec.type == KeyType::table_array) continue;
      std::string key;
      if (spec_prefix.empty()) {
        if (name.find("[]") != std::string::npos) continue;
        key = name;
      } else {
        if (name.rfind(spec_prefix, 0) != 0) continue;
        key = element_prefix + name.substr(spec_prefix.size());
      }
      if (out.entries_.count(key)) continue;
      if (spec.default_value.empty()) {
        if (spec.optional) continue;
        const std::string loc = element_prefix.empty() ? out.file_ : where_of_array(element_prefix);
        fail(loc, key, "required key is missing");
      }
      auto doc = toml::parse(fmt::format("v = {}", spec.default_value));
      out.entries_[key] =
          ParamEntry{convert(spec, *doc.get("v"), key, "default"), "default", false};
    }
  }

  std::string where_of_array(const std::string& element_prefix) const {
    auto it = element_where.find(element_prefix);
    return it == element_where.end() ? out.file_ : it->second;
  }

  void apply_override(toml::table& root, const std::string& text) {
    const auto eq = text.find('=');
    const std::string origin = fmt::format("--set {}", text);
    if (eq == std::string::npos || eq == 0)
      throw InputError(fmt::format("{}: expected key=value", origin));
    // "key = value" (spaces around '=', as in a scene file) means the same as "key=value".
    const std::string key = trim(text.substr(0, eq));
    const std::string raw = trim(text.substr(eq + 1));
    if (key.empty()) throw InputError(fmt::format("{}: expected key=value", origin));
    if (key.find_first_of(" \t") != std::string::npos)
      throw InputError(
          fmt::format("{}: '{}' is not a key: a key has no spaces inside", origin, key));
    toml::table parsed;
    try {
      parsed = toml::parse(fmt::format("v = {}", raw));
    } catch (const toml::parse_error&) {
      try {
        parsed = toml::parse(fmt::format("v = \"{}\"", raw));
      } catch (const toml::parse_error& e) {
        throw InputError(
            fmt::format("{}: {}: cannot parse value: {}", origin, key, e.description()));
      }
    }
    // Walk "a.b[2].c", creating tables as needed.
    toml::table* table = &root;
    std::size_t pos = 0;
    while (true) {
      const auto dot = key.find('.', pos);
      std::string part = key.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
      if (part.empty()) throw InputError(fmt::format("{}: {}: malformed key", origin, key));
      if (dot == std::string::npos) {
        if (part.find('[') != std::string::npos)
          throw InputError(fmt::format("{}: {}: malformed key", origin, key));
        table->insert_or_assign(part, *parsed.get("v"));
        break;
      }
      const auto bracket = part.find('[');
      if (bracket != std::string::npos) {
        const std::string array_name = part.substr(0, bracket);
        const std::size_t index = table_index(origin, key, pos, array_name, part.substr(bracket));
        auto* arr = table->get_as<toml::array>(array_name);
        if (!arr || index >= arr->size() || !arr->get(index)->is_table())
          throw InputError(fmt::format("{}: {}: there is no [[{}]] table number {} in {}", origin,
                                       key, array_name, index, out.file_));
        table = arr->get(index)->as_table();
      } else {
        if (!table->contains(part)) table->insert(part, toml::table{});
        table = table->get_as<toml::table>(part);
        if (!table) throw InputError(fmt::format("{}: {}: '{}' is not a table", origin, key, part));
      }
      pos = dot + 1;
    }
    override_origin[key] = origin;
  }
};

Params Params::load(const std::string& path, const std::vector<std::string>& overrides,
                    const std::string& shown_as) {
  Params p;
  const std::string& file = shown_as.empty() ? path : shown_as;
  p.file_ = file;
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto line = e.source().begin.line;
    if (line == 0)
      throw InputError(fmt::format("{}: cannot read scene file: {}", file, e.description()));
    throw InputError(fmt::format("{}:{}: parse error: {}", file, line, e.description()));
  }
  ParamsBuilder b{p, {}, {}};
  for (const auto& o : overrides)
    b.apply_override(root, o);
  b.walk(root, "");
  b.fill_defaults("", "");
  for (const auto& spec : scene_keys()) {
    if (spec.type != KeyType::table_array) continue;
    const std::string name(spec.name);
    for (std::size_t i = 0; i < p.count(name); ++i)
      b.fill_defaults(fmt::format("{}[{}]", name, i), name + "[]");
  }
  check_scene_rules(p);
  return p;
}

const ParamEntry& Params::at(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) throw std::logic_error("scene key not set: " + key);
  return it->second;
}

double Params::real(const std::string& key) const {
  return std::get<double>(at(key).value);
}
std::int64_t Params::integer(const std::string& key) const {
  return std::get<std::int64_t>(at(key).value);
}
bool Params::boolean(const std::string& key) const {
  return std::get<bool>(at(key).value);
}
const std::string& Params::text(const std::string& key) const {
  return std::get<std::string>(at(key).value);
}
Vec3 Params::vec3(const std::string& key) const {
  return std::get<Vec3>(at(key).value);
}
bool Params::has(const std::string& key) const {
  return entries_.count(key) > 0;
}
bool Params::given(const std::string& key) const {
  auto it = entries_.find(key);
  return it != entries_.end() && it->second.given;
}
std::size_t Params::count(const std::string& array) const {
  auto it = array_counts_.find(array);
  return it == array_counts_.end() ? 0 : it->second;
}
std::string Params::element(const std::string& array, std::size_t i, const std::string& field) {
  return fmt::format("{}[{}].{}", array, i, field);
}

void Params::fail(const std::string& key, const std::string& message) const {
  auto it = entries_.find(key);
  const std::string loc =
      it == entries_.end() || it->second.where == "default" ? file_ : it->second.where;
  throw InputError(fmt::format("{}: {}: {}", loc, key, message));
}

namespace {
std::string toml_real(double x) {
  std::string s = fmt::format("{:.17g}", x);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string toml_literal(const ParamValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>) {
          return toml_real(x);
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          return fmt::format("{}", x);
        } else if constexpr (std::is_same_v<T, bool>) {
          return x ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          std::ostringstream os;
          os << toml::value<std::string>(x);
          return os.str();
        } else {
          return fmt::format("[{}, {}, {}]", toml_real(x.x()), toml_real(x.y()), toml_real(x.z()));
        }
      },
      v);
}
} // namespace

std::string Params::literal(const std::string& key) const {
  return toml_literal(at(key).value);
}

std::string Params::resolved_toml() const {
  std::string out;
  for (const auto& [key, entry] : entries_)
    if (key.find('[') == std::string::npos)
      out += fmt::format("{} = {}\n", key, toml_literal(entry.value));
  for (const auto& [array, n] : array_counts_) {
    for (std::size_t i = 0; i < n; ++i) {
      out += fmt::format("\n[[{}]]\n", array);
      const std::string prefix = fmt::format("{}[{}].", array, i);
      for (auto it = entries_.lower_bound(prefix);
           it != entries_.end() && it->first.rfind(prefix, 0) == 0; ++it)
        out += fmt::format("{} = {}\n", it->first.substr(prefix.size()),
                           toml_literal(it->second.value));
    }
  }
  return out;
}

} // namespace elbow
