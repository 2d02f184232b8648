#include "io/toml_config.hpp"

#include <filesystem>
#include <sstream>

namespace dem::io {

namespace {
std::string join(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }
std::string list(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}
}  // namespace

std::string show_node(const toml::node& n) {
  std::ostringstream o;
  n.visit([&](const auto& v) { o << v; });
  return o.str();
}

toml::table parse_toml(const std::string& path_or_text, bool from_text) {
  if (!from_text) {
    std::error_code ec;
    if (std::filesystem::is_directory(path_or_text, ec))
      throw ConfigError(path_or_text + " is a directory, not a TOML file");
    if (!std::filesystem::exists(path_or_text, ec)) throw ConfigError(path_or_text + ": no such file");
  }
  try {
    return from_text ? toml::parse(path_or_text) : toml::parse_file(path_or_text);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << (from_text ? std::string("config") : path_or_text) << ":" << e.source().begin.line << ":"
      << e.source().begin.column << ": " << e.description();
    throw ConfigError(o.str());
  }
}

void apply_overrides(toml::table& t, const std::vector<std::string>& sets) {
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError("--set " + s + ": expected key=value, e.g. --set impact.body1.radius=0.01");
    const std::string key = s.substr(0, eq), value = s.substr(eq + 1);
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      // Bare words are taken as strings: --set impact.target=wall
      parsed = toml::table{{"v", value}};
    }
    toml::table* cur = &t;
    std::size_t start = 0;
    for (;;) {
      const auto dot = key.find('.', start);
      const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (part.empty()) throw ConfigError("--set " + s + ": empty component in key '" + key + "'");
      if (dot == std::string::npos) {
        cur->insert_or_assign(part, *parsed.get("v"));
        break;
      }
      auto* next = (*cur)[part].as_table();
      if (!next) {
        if ((*cur).contains(part))
          throw ConfigError("--set " + s + ": '" + key.substr(0, dot) + "' is a value, not a table");
        cur->insert_or_assign(part, toml::table{});
        next = (*cur)[part].as_table();
      }
      cur = next;
      start = dot + 1;
    }
  }
}

void require_known_keys(const toml::table& t, const std::string& where, const std::vector<std::string>& allowed) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == key;
    if (!ok)
      throw ConfigError("unknown key '" + join(where, key) + "'" + (where.empty() ? "" : " in [" + where + "]") +
                        "; allowed: " + list(allowed));
  }
}

double get_number(const toml::table& t, const std::string& where, const std::string& key, double fallback) {
  const toml::node* n = t.get(key);
  if (!n) return fallback;
  if (auto d = n->value<double>()) return *d;  // integers convert too
  throw ConfigError(join(where, key) + " = " + show_node(*n) + " is not allowed: expected a number");
}

std::string get_string(const toml::table& t, const std::string& where, const std::string& key,
                       const std::string& fallback, const std::vector<std::string>& allowed) {
  const toml::node* n = t.get(key);
  if (!n) return fallback;
  const auto s = n->value<std::string>();
  if (!s) throw ConfigError(join(where, key) + " = " + show_node(*n) + " is not allowed: expected a string");
  if (!allowed.empty()) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == *s;
    if (!ok) throw ConfigError(join(where, key) + " = \"" + *s + "\" is not allowed; allowed: " + list(allowed));
  }
  return *s;
}

bool get_bool(const toml::table& t, const std::string& where, const std::string& key, bool fallback) {
  const toml::node* n = t.get(key);
  if (!n) return fallback;
  if (n->is_boolean()) return *n->value<bool>();
  throw ConfigError(join(where, key) + " = " + show_node(*n) + " is not allowed: expected true or false");
}

Vec3 get_vec3(const toml::table& t, const std::string& where, const std::string& key, const Vec3& fallback) {
  const toml::node* n = t.get(key);
  if (!n) return fallback;
  const toml::array* a = n->as_array();
  Vec3 v;
  if (a && a->size() == 3) {
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      const auto d = (*a)[k].value<double>();
      ok = ok && d.has_value();
      if (d) v[k] = *d;
    }
    if (ok) return v;
  }
  throw ConfigError(join(where, key) + " = " + show_node(*n) + " is not allowed: expected an array of 3 numbers");
}

const toml::table* get_table(const toml::table& t, const std::string& where, const std::string& key) {
  const toml::node* n = t.get(key);
  if (!n) return nullptr;
  if (const toml::table* tt = n->as_table()) return tt;
  throw ConfigError(join(where, key) + " = " + show_node(*n) + " is not allowed: expected a table [" + join(where, key) +
                    "]");
}

}  // namespace dem::io
