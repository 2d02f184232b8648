#include "io/measured_data.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/text.hpp"

namespace dem::io {

namespace {
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}
std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}
std::string shown(std::string_view s) {
  constexpr std::size_t max = 40;
  std::string out;
  for (char ch : s.substr(0, max)) out += (ch >= 32 && ch < 127) ? ch : '?';
  return "'" + out + (s.size() > max ? "...'" : "'");
}
}  // namespace

namespace {
// What a column holds, and the factor to SI (a stress column: to Pa, then times the shear area).
enum class Quantity { normal, peak, displacement, shear, dilation };
struct ColumnName {
  const char* name;
  Quantity quantity;
  double to_si;
  bool stress;
};
constexpr ColumnName column_names[] = {
    {"normal_load_N", Quantity::normal, 1.0, false},          {"normal_load_kN", Quantity::normal, 1e3, false},
    {"normal_stress_Pa", Quantity::normal, 1.0, true},        {"normal_stress_kPa", Quantity::normal, 1e3, true},
    {"peak_shear_force_N", Quantity::peak, 1.0, false},       {"peak_shear_force_kN", Quantity::peak, 1e3, false},
    {"peak_shear_stress_Pa", Quantity::peak, 1.0, true},      {"peak_shear_stress_kPa", Quantity::peak, 1e3, true},
    {"displacement_m", Quantity::displacement, 1.0, false},   {"displacement_mm", Quantity::displacement, 1e-3, false},
    {"shear_force_N", Quantity::shear, 1.0, false},           {"shear_force_kN", Quantity::shear, 1e3, false},
    {"shear_stress_Pa", Quantity::shear, 1.0, true},          {"shear_stress_kPa", Quantity::shear, 1e3, true},
    {"dilation_m", Quantity::dilation, 1.0, false},           {"dilation_mm", Quantity::dilation, 1e-3, false},
    {"vertical_displacement_m", Quantity::dilation, 1.0, false},
    {"vertical_displacement_mm", Quantity::dilation, 1e-3, false},
};
constexpr int quantities = 5;
const char* quantity_name(Quantity q) {
  constexpr const char* names[] = {"normal load or stress", "peak shear force or stress", "displacement",
                                   "shear force or stress", "dilation"};
  return names[static_cast<int>(q)];
}
std::string accepted_columns() {
  std::string t;
  for (const auto& c : column_names) {
    if (!t.empty()) t += ", ";
    t += c.name;
  }
  return t;
}
}  // namespace

MeasuredData parse_measured(std::string_view text, const std::string& name, std::size_t min_loads, double area_m2) {
  auto fail = [&](std::size_t line, const std::string& what) -> MeasuredDataError {
    return MeasuredDataError(name + ":" + std::to_string(line) + ": " + what);
  };
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte-order mark (spreadsheets)
  MeasuredData d;
  std::vector<std::string> header;
  std::vector<const ColumnName*> column;  // per column of the file
  int at[quantities];                      // the file's column of each quantity (-1: absent)
  double last_raw = 0.0, last_x_raw = 0.0;  // the previous load and displacement, in the file's units
  std::size_t line_no = 0, start = 0, last_line = 0;
  while (start <= text.size()) {
    const auto nl = text.find('\n', start);
    const std::string_view raw = text.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start);
    start = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    last_line = line_no;
    const auto fields = split(line);
    if (header.empty()) {
      for (auto f : fields) header.emplace_back(f);
      std::fill(std::begin(at), std::end(at), -1);
      std::string got;
      for (const auto& h : header) {
        if (!got.empty()) got += ',';
        got += shown(h);
      }
      const std::string expected =
          "; expected the columns normal_load_N,peak_shear_force_N (peaks) or "
          "normal_load_N,displacement_m,shear_force_N[,dilation_m] (curves), in any order, each with its unit "
          "as the suffix (accepted: " + accepted_columns() + ")";
      for (std::size_t c = 0; c < header.size(); ++c) {
        const ColumnName* known = nullptr;
        for (const auto& n : column_names)
          if (header[c] == n.name) known = &n;
        if (!known) throw fail(line_no, "the header is " + got + ": column " + shown(header[c]) + " is none of them" + expected);
        int& slot = at[static_cast<int>(known->quantity)];
        if (slot >= 0)
          throw fail(line_no, "the header is " + got + ": the " + quantity_name(known->quantity) + " is given twice (" +
                                  header[slot] + " and " + header[c] + ")");
        slot = static_cast<int>(c);
        column.push_back(known);
      }
      auto has = [&](Quantity q) { return at[static_cast<int>(q)] >= 0; };
      const bool peaks = header.size() == 2 && has(Quantity::normal) && has(Quantity::peak);
      const bool curves = (header.size() == 3 || header.size() == 4) && has(Quantity::normal) &&
                          has(Quantity::displacement) && has(Quantity::shear) &&
                          (header.size() == 3 || has(Quantity::dilation));
      if (!peaks && !curves) throw fail(line_no, "the header is " + got + expected);
      for (std::size_t c = 0; c < header.size(); ++c)
        if (column[c]->stress && !(area_m2 > 0.0))
          throw fail(line_no, "column " + header[c] + " is a stress; its force needs the shear area of the box, "
                                  "which comes from the configuration (--config), and none was given");
      d.has_curves = curves;
      d.has_dilation = has(Quantity::dilation);
      continue;
    }
    if (fields.size() != header.size())
      throw fail(line_no, std::to_string(fields.size()) + " value(s), the header has " + std::to_string(header.size()) +
                              " columns (a missing or extra column)");
    std::vector<double> v(fields.size());
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string_view f = fields[c];
      const char* end = f.data() + f.size();
      const auto [ptr, ec] = std::from_chars(f.data(), end, v[c]);
      if (f.empty() || ec != std::errc() || ptr != end || !std::isfinite(v[c]))
        throw fail(line_no, "column " + header[c] + " is " + shown(f) + ", not a finite number");
      // A curve's force may dip below zero (load-cell zero, noise at the start); a peak may not.
      const Quantity q = column[c]->quantity;
      const bool may_be_negative = q == Quantity::dilation || q == Quantity::shear;
      if (!may_be_negative && v[c] < 0.0)
        throw fail(line_no, "column " + header[c] + " is " + std::string(f) + "; it may not be negative");
    }
    // In SI: forces [N] (a stress times the area), displacements [m].
    auto si = [&](Quantity q) {
      const int c = at[static_cast<int>(q)];
      return v[c] * column[c]->to_si * (column[c]->stress ? area_m2 : 1.0);
    };
    const int normal = at[static_cast<int>(Quantity::normal)];
    const std::string& normal_col = header[normal];
    const double load = si(Quantity::normal);
    if (!(v[normal] > 0.0)) throw fail(line_no, normal_col + " is " + std::string(fields[normal]) + "; a load must be > 0");
    if (!d.has_curves) {
      if (!d.normal_loads_N.empty() && !(load > d.normal_loads_N.back()))
        throw fail(line_no, normal_col + " " + std::string(fields[normal]) + " does not increase (the row before has " +
                                short_number(last_raw) + "); give the loads in increasing order");
      last_raw = v[normal];
      d.normal_loads_N.push_back(load);
      d.peak_shear_force_N.push_back(si(Quantity::peak));
      continue;
    }
    if (d.curves.empty() || load != d.curves.back().normal_load_N) {
      if (!d.curves.empty() && !(load > d.curves.back().normal_load_N))
        throw fail(line_no, normal_col + " " + std::string(fields[normal]) + " after the curve at " +
                                short_number(last_raw) +
                                ": the loads do not increase (keep the rows of each load together, loads in "
                                "increasing order)");
      last_raw = v[normal];
      d.curves.push_back({load, {}, {}, {}});
    }
    MeasuredCurve& c = d.curves.back();
    const int disp = at[static_cast<int>(Quantity::displacement)];
    const double x = si(Quantity::displacement);
    if (!c.displacement_m.empty() && x < c.displacement_m.back())
      throw fail(line_no, header[disp] + " " + std::string(fields[disp]) + " is below the row before's (" +
                              short_number(last_x_raw) + "): a curve must not go back");
    last_x_raw = v[disp];
    c.displacement_m.push_back(x);
    c.shear_force_N.push_back(si(Quantity::shear));
    if (d.has_dilation) c.dilation_m.push_back(si(Quantity::dilation));
  }
  if (header.empty()) throw fail(line_no, "no header and no data (an empty file)");
  if (d.has_curves) {
    for (const auto& c : d.curves) {
      if (c.displacement_m.size() < 3)
        throw fail(last_line, "the curve at " + short_number(c.normal_load_N) + " N has " +
                                  std::to_string(c.displacement_m.size()) + " point(s); a curve needs at least 3");
      d.normal_loads_N.push_back(c.normal_load_N);
      d.peak_shear_force_N.push_back(*std::max_element(c.shear_force_N.begin(), c.shear_force_N.end()));
    }
  }
  if (d.normal_loads_N.size() < min_loads)
    throw fail(last_line, std::to_string(d.normal_loads_N.size()) +
                              " normal load(s); a Mohr-Coulomb fit and a calibration need at least 2");
  return d;
}

MeasuredData read_measured(const std::string& path, std::size_t min_loads, double area_m2) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeasuredDataError("cannot read the measured-data file " + path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_measured(text, path, min_loads, area_m2);
}

std::string joined(const std::vector<std::string>& paths) {
  std::string s;
  for (const auto& p : paths) s += (s.empty() ? "" : " ") + p;
  return s;
}

MeasuredData read_measured(const std::vector<std::string>& paths, std::size_t min_loads, double area_m2) {
  if (paths.empty()) throw MeasuredDataError("no measured-data file given");
  if (paths.size() == 1) return read_measured(paths.front(), min_loads, area_m2);
  // Each file holds one load or more; the loads of all files together make the data set.
  std::vector<MeasuredData> parts;
  for (const auto& p : paths) parts.push_back(read_measured(p, 1, area_m2));
  for (std::size_t f = 1; f < parts.size(); ++f)
    if (parts[f].has_curves != parts[0].has_curves || parts[f].has_dilation != parts[0].has_dilation)
      throw MeasuredDataError(paths[f] + " holds " + (parts[f].has_curves ? "curves" : "peaks") +
                              (parts[f].has_dilation ? " with dilation" : "") + ", " + paths[0] + " " +
                              (parts[0].has_curves ? "curves" : "peaks") + (parts[0].has_dilation ? " with dilation" : "") +
                              ": the files of one data set must hold the same columns");
  struct Row {
    double load, peak;
    std::size_t file, index;
  };
  std::vector<Row> rows;
  for (std::size_t f = 0; f < parts.size(); ++f)
    for (std::size_t k = 0; k < parts[f].normal_loads_N.size(); ++k)
      rows.push_back({parts[f].normal_loads_N[k], parts[f].peak_shear_force_N[k], f, k});
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.load < b.load; });
  MeasuredData d;
  d.has_curves = parts[0].has_curves;
  d.has_dilation = parts[0].has_dilation;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (k > 0 && rows[k].load == rows[k - 1].load) {
      std::ostringstream o;
      o << "normal load " << rows[k].load << " N is in " << paths[rows[k - 1].file] << " and in " << paths[rows[k].file]
        << ": each load is one test, in one file";
      throw MeasuredDataError(o.str());
    }
    d.normal_loads_N.push_back(rows[k].load);
    d.peak_shear_force_N.push_back(rows[k].peak);
    if (d.has_curves) d.curves.push_back(parts[rows[k].file].curves[rows[k].index]);
  }
  if (d.normal_loads_N.size() < min_loads)
    throw MeasuredDataError(joined(paths) + ": " + std::to_string(d.normal_loads_N.size()) +
                            " normal load(s) in all; a Mohr-Coulomb fit and a calibration need at least " +
                            std::to_string(min_loads));
  return d;
}

}  // namespace dem::io
