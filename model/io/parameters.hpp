#pragma once
// The shear-box configuration's parameter table: every key of the TOML document declared once, with
// its unit, its allowed values, what it shapes (the settled sample, the test, the series) and one doc
// line. The reader, the range checks, `shearbox config --dump`, the resolved config.toml, the
// configuration reference (docs/configuration.md, `shearbox config --reference`) and the check that a
// saved sample fits a run all come from this table. Defaults are the default-constructed
// SeriesConfig's (the paper's parameters); the table never restates them.
#include <functional>
#include <string>
#include <variant>
#include <vector>

namespace dem::io {

struct SeriesConfig;

using Value = std::variant<double, bool, std::string, std::vector<double>>;

enum class Kind { number, integer, boolean, choice, number_list };
// What a key shapes: keys of stage `sample` are used to make the settled, bonded sample, so a saved
// sample can only serve a run whose `sample` keys equal its own; `test` keys act in each shear test
// and `series` keys in the analysis and outputs: a run applies its own.
enum class Stage { sample, test, series };

struct Parameter {
  std::string section, key, unit, doc;
  Kind kind = Kind::number;
  Stage stage = Stage::sample;
  // Numbers, integers and list entries: finite, and within [lo, hi] (an open end excludes the bound).
  double lo = 0.0, hi = 0.0;
  bool lo_open = false, hi_open = false;
  bool empty_allowed = false;        // Kind::number_list: an empty array is allowed (the key is not used)
  std::vector<std::string> choices;  // Kind::choice
  std::function<Value(const SeriesConfig&)> get;
  std::function<void(SeriesConfig&, const Value&)> set;

  std::string name() const { return section + "." + key; }
  // "in (0, 0.5)", "a whole number in [1, 100]", "true or false", "one of: a, b", ...
  std::string allowed() const;
  // Empty when v is allowed, else the reason (the message names key, value and what is allowed).
  std::string refuse(const Value& v) const;
};

// The table, in the document's order (sections, then keys).
const std::vector<Parameter>& parameters();
const std::vector<std::string>& sections();
const Parameter* find_parameter(const std::string& dotted_key);

// A value as it is written in TOML: numbers in their shortest form that reads back to the same bits.
std::string format_value(const Parameter& p, const Value& v);
std::string format_number(double v);

// The keys whose values differ between two configurations (of the given stages; all when empty),
// as "key = a (here b)" lines.
std::vector<std::string> differing_keys(const SeriesConfig& a, const SeriesConfig& b,
                                        const std::vector<Stage>& stages = {});

// The configuration reference as a Markdown page.
std::string parameters_markdown();

}  // namespace dem::io
