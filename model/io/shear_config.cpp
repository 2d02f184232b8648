#include "io/shear_config.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "analysis/mohr_coulomb.hpp"
#include "contact/registry.hpp"
#include "io/parameters.hpp"
#include "io/toml_config.hpp"

namespace dem::io {

namespace {
// `key = value  # [unit] doc` lines, section by section, from the parameter table (without the
// comments when !commented).
std::string document(const SeriesConfig& c, const std::string& header, bool commented = true) {
  std::ostringstream o;
  o << header;
  for (const auto& s : sections()) {
    o << "\n[" << s << "]\n";
    for (const auto& p : parameters()) {
      if (p.section != s) continue;
      std::string line = p.key + " = " + format_value(p, p.get(c));
      if (!commented) {
        o << line << "\n";
        continue;
      }
      if (line.size() < 26) line.resize(26, ' ');
      o << line << "  # " << (p.unit == "-" ? "" : "[" + p.unit + "] ") << p.doc << "\n";
    }
  }
  return o.str();
}

Value parse_value(const Parameter& p, const toml::node& n) {
  auto number = [&](const toml::node& x) -> std::optional<double> {
    if (x.is_integer()) return static_cast<double>(*x.value<std::int64_t>());
    if (x.is_floating_point()) return *x.value<double>();
    return std::nullopt;
  };
  auto wrong = [&](const char* expected) {
    const std::string allowed = p.allowed();
    return ConfigError(p.name() + " = " + show_node(n) + " is not allowed: expected " + expected +
                       (allowed == expected ? "" : " (" + allowed + ")"));
  };
  switch (p.kind) {
    case Kind::number:
    case Kind::integer:
      if (const auto d = number(n)) return *d;
      throw wrong("a number");
    case Kind::boolean:
      if (n.is_boolean()) return *n.value<bool>();
      throw wrong("true or false");
    case Kind::choice:
      if (n.is_string()) return *n.value<std::string>();
      throw wrong("a string");
    case Kind::number_list: {
      const toml::array* a = n.as_array();
      if (!a) throw wrong("an array of numbers");
      std::vector<double> v;
      for (const auto& x : *a) {
        const auto d = number(x);
        if (!d) throw wrong("an array of numbers");
        v.push_back(*d);
      }
      return v;
    }
  }
  throw wrong("a value");
}
}  // namespace

std::string default_shear_toml() {
  const SeriesConfig defaults;
  return document(defaults, "# shearbox: the direct shear test of Kotrocz & Kerenyi (2016) with the paper's parameters (Table 1).\n"
                                  "# Every key, its unit and meaning: docs/configuration.md.\n");
}

SeriesConfig read_series(const toml::table& root) {
  require_known_keys(root, "", sections());
  std::vector<const toml::table*> tables;
  for (const auto& s : sections()) {
    const toml::table* t = get_table(root, "", s);
    if (t) {
      std::vector<std::string> keys;
      for (const auto& p : parameters())
        if (p.section == s) keys.push_back(p.key);
      require_known_keys(*t, s, keys);
    }
    tables.push_back(t);
  }
  SeriesConfig c;
  for (const auto& p : parameters()) {
    const toml::table* t = tables[std::find(sections().begin(), sections().end(), p.section) - sections().begin()];
    const toml::node* n = t ? t->get(p.key) : nullptr;
    // Absent keys keep their defaults, set again so that derived fields (E from G and nu) follow.
    const Value v = n ? parse_value(p, *n) : p.get(c);
    if (const std::string why = p.refuse(v); !why.empty())
      throw ConfigError(p.name() + " = " + format_value(p, v) + " is not allowed: " + why);
    p.set(c, v);
  }
  ShearBoxConfig& b = c.box;
  // A square or rectangular box's shear area is its own section ("box"). "d64", the default (the paper's
  // stated box), yields to it; "d60", a choice for the paper's cylinder only, is refused.
  if (b.shape != "cylinder") {
    if (c.area == "d60")
      throw ConfigError("series.area = \"d60\" is not allowed with geometry.shape = \"" + b.shape +
                        "\": it is the area the paper's Table 3 implies for its cylinder; a " + b.shape +
                        " box's shear area is its section (\"box\", which \"d64\", the default, becomes)");
    c.area = "box";
  }
  try {
    validate(b);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  // The shear makes shear_distance / shear_speed / record_interval records; the peak's moving average needs them.
  const double records = std::floor(b.shear_distance / b.shear_speed / b.record_interval + 1e-9);
  if (records < c.peak_window)
    throw ConfigError("series.peak_window = " + std::to_string(c.peak_window) + " is not allowed: the shear makes only " +
                      std::to_string(static_cast<long long>(records)) + " record(s) (protocol.shear_distance / protocol.shear_speed / "
                      "protocol.record_interval); the window must not exceed them");
  // Normal stresses [kPa] become loads on the shear area (series.area, or the square's section). Given both,
  // the reader cannot tell which one is meant.
  if (!c.normal_stresses.empty()) {
    const toml::table* series = tables[std::find(sections().begin(), sections().end(), "series") - sections().begin()];
    if (series && series->contains("normal_loads"))
      throw ConfigError("series.normal_stresses = " + format_value(*find_parameter("series.normal_stresses"), c.normal_stresses) +
                        " and series.normal_loads = " + format_value(*find_parameter("series.normal_loads"), c.normal_loads) +
                        " are both given: give the normal loads [N] or the normal stresses [kPa], not both");
    const double area = shear_area(c);
    c.normal_loads.clear();
    for (double kpa : c.normal_stresses) c.normal_loads.push_back(kpa * 1e3 * area);
    c.normal_stresses.clear();
    check_loads(c, c.normal_loads, "series.normal_stresses (as loads on " + format_number(area) + " m^2)");
  } else {
    check_loads(c, c.normal_loads, "series.normal_loads");
  }
  return c;
}

void check_loads(const SeriesConfig& c, const std::vector<double>& loads, const std::string& what) {
  const ShearBoxConfig& b = c.box;
  for (std::size_t k = 0; k < loads.size(); ++k) {
    if (!(std::isfinite(loads[k]) && loads[k] > 0.0))
      throw ConfigError(what + ": " + format_number(loads[k]) + " N is not allowed: every load must be a finite number > 0 [N]");
    for (std::size_t m = 0; m < k; ++m)
      if (loads[m] == loads[k])
        throw ConfigError(what + ": " + format_number(loads[k]) + " N appears twice; each load is one test");
  }
  // A load the disk cannot apply: more than one layer of the largest spheres under the disk carries at
  // a wall overlap of 30 % of their radius (beyond that the Hertz law is far outside its range).
  const double r = b.radius_max, Estar = b.soil.young_modulus / (1 - b.soil.poisson_ratio * b.soil.poisson_ratio);
  const double per_sphere = 4.0 / 3.0 * Estar * std::sqrt(r) * std::pow(0.3 * r, 1.5);
  const double spheres_under_disk = section(b).area() / (pi * b.radius_max * b.radius_max);
  for (double load : loads)
    if (load > per_sphere * spheres_under_disk)
      throw ConfigError(what + ": " + format_number(load) + " N is more than the disk can apply to this bed (about " +
                        format_number(std::round(per_sphere * spheres_under_disk)) +
                        " N would push one layer of the largest spheres 30 % of their radius into the disk)");
}

RunEstimate estimate_run(const SeriesConfig& c) {
  const ShearBoxConfig& b = c.box;
  const double a = b.radius_min, r = b.radius_max;
  const double mean_r3 = a == r || b.size_distribution != "uniform_radius" ? 0.5 * (a * a * a + r * r * r)
                                                                          : (std::pow(r, 4) - std::pow(a, 4)) / (4 * (r - a));
  const double solid = (1 - b.fill_porosity) * section(b).area() * 2 * b.ring_height;
  RunEstimate e;
  e.particles = solid / (4.0 / 3.0 * pi * mean_r3);
  // At most: one settling, and for frictionless deposition each top-up round and the settling with friction.
  const int settlings = b.preparation == "frictionless_deposition" ? preparation_max_top_ups + 2 : 1;
  e.settle_steps = settlings * (b.settle_time_max + b.settle_damping_time_max) / b.dt;
  for (double load : c.normal_loads) {  // the mean test (the fast protocol's speed depends on the load)
    const ShearBoxConfig t = test_protocol(b, load);
    e.test_steps += (t.load_ramp_time + t.load_hold_time + t.shear_distance / t.shear_speed) / test_step(t) /
                    double(c.normal_loads.size());
  }
  const double tests = double(c.normal_loads.size()) * c.seeds;
  // Per particle: its state and ~20 neighbour pairs with their history; the samples and the running tests.
  const double per_test = e.particles * 1200.0 + e.particles * 20 * 150.0;
  e.memory_bytes = per_test * (c.seeds + std::min<double>(c.threads, tests));
  e.run_time_s = e.particles * cost_per_particle_step_s * (e.settle_steps * c.seeds + e.test_steps * tests) /
                 std::min<double>(c.threads, tests);
  return e;
}

void check_run_size(const SeriesConfig& c, bool force) {
  const RunEstimate e = estimate_run(c);
  if (force) return;
  if (e.memory_bytes > max_memory_bytes || e.run_time_s > max_run_time_s)
    throw ConfigError("this run is estimated at " + format_number(std::round(e.particles)) + " particles, " +
                      format_number(std::round(e.memory_bytes / (1 << 20))) + " MiB and " +
                      format_number(std::round(e.run_time_s)) + " s; the guard refuses more than " +
                      format_number(max_memory_bytes / (1 << 20)) + " MiB or " + format_number(max_run_time_s) +
                      " s (check geometry.box_radius or box_length, geometry.ring_height and the particle radii; --force runs it)");
}

std::string to_toml(const SeriesConfig& c) { return document(c, "# resolved configuration of this run\n"); }
std::string canonical_toml(const SeriesConfig& c) { return document(c, "", false); }

SeriesConfig load_series(const std::string& file, const std::vector<std::string>& sets) {
  toml::table t = file.empty() ? parse_toml(default_shear_toml(), true) : parse_toml(file);
  // Stresses set on the command line replace the loads of the file (or of the defaults), unless loads are set too.
  auto set_on_command_line = [&](const std::string& key) {
    return std::any_of(sets.begin(), sets.end(), [&](const std::string& s) { return s.rfind(key + "=", 0) == 0; });
  };
  if (set_on_command_line("series.normal_stresses") && !set_on_command_line("series.normal_loads"))
    if (toml::table* series = t["series"].as_table()) series->erase("normal_loads");
  apply_overrides(t, sets);
  return read_series(t);
}

double shear_area(const SeriesConfig& c) {
  if (c.box.shape != "cylinder") return section(c.box).area();
  if (c.area == "box") return analysis::circle_area(2.0 * c.box.box_radius);
  return analysis::circle_area(c.area == "d60" ? 0.060 : 0.064);
}

namespace {
// Writes content to tmp and syncs it; on any failure removes tmp and throws naming the file and the cause.
void write_synced(const std::string& tmp, const std::string& content) {
  auto fail = [&](int fd, const std::string& what) {
    const std::string cause = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + tmp + ": " + what + " failed (" + cause + ")");
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) fail(-1, "open");
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t w = ::write(fd, content.data() + done, content.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail(fd, "write");
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) fail(fd, "fsync");
  if (::close(fd) != 0) fail(-1, "close");
}
}  // namespace

void write_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  write_synced(tmp, content);
  std::filesystem::rename(tmp, path);
}

void write_all_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> written;
  try {
    for (const auto& [path, content] : files) {
      write_synced(path + ".tmp", content);
      written.push_back(path);
    }
  } catch (...) {
    for (const auto& p : written) ::unlink((p + ".tmp").c_str());
    throw;
  }
  for (const auto& p : written) std::filesystem::rename(p + ".tmp", p);
}

}  // namespace dem::io
