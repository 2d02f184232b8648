#pragma once
// TOML configuration helpers shared by every command: strict key checking, typed getters whose errors
// name the key, the value and what is allowed, and `--set key=value` overrides.
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/vec.hpp"

namespace dem::io {

// Error in user input: the message names the key, the value and what is allowed.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parses a TOML file (or the text itself when from_text is set); parse errors name the line.
toml::table parse_toml(const std::string& path_or_text, bool from_text = false);
// Applies "dotted.key=value" overrides (the value is TOML: 0.01, "wall", [0, 0, 1], true).
void apply_overrides(toml::table& t, const std::vector<std::string>& sets);
// Rejects any key of table `t` (at `where`) not in `allowed`.
void require_known_keys(const toml::table& t, const std::string& where, const std::vector<std::string>& allowed);

double get_number(const toml::table& t, const std::string& where, const std::string& key, double fallback);
std::string get_string(const toml::table& t, const std::string& where, const std::string& key,
                       const std::string& fallback, const std::vector<std::string>& allowed);
bool get_bool(const toml::table& t, const std::string& where, const std::string& key, bool fallback);
Vec3 get_vec3(const toml::table& t, const std::string& where, const std::string& key, const Vec3& fallback);
// A node as the user wrote it (for messages).
std::string show_node(const toml::node& n);
const toml::table* get_table(const toml::table& t, const std::string& where, const std::string& key);

}  // namespace dem::io
