#include "io/measured_data.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>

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

MeasuredData parse_measured(std::string_view text, const std::string& name, std::size_t min_loads) {
  const std::vector<std::string> peaks_cols = {"normal_load_N", "peak_shear_force_N"};
  const std::vector<std::string> curve_cols = {"normal_load_N", "displacement_m", "shear_force_N", "dilation_m"};
  auto fail = [&](std::size_t line, const std::string& what) -> MeasuredDataError {
    return MeasuredDataError(name + ":" + std::to_string(line) + ": " + what);
  };
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte-order mark (spreadsheets)
  MeasuredData d;
  std::vector<std::string> header;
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
      const bool peaks = header == peaks_cols;
      const bool curves = (header.size() == 3 || header.size() == 4) &&
                          std::equal(header.begin(), header.end(), curve_cols.begin());
      if (!peaks && !curves) {
        std::string got;
        for (const auto& h : header) {
          if (!got.empty()) got += ',';
          got += shown(h);
        }
        throw fail(line_no, "the header is " + got +
                                "; expected the columns normal_load_N,peak_shear_force_N (peaks) or "
                                "normal_load_N,displacement_m,shear_force_N[,dilation_m] (curves)");
      }
      d.has_curves = curves;
      d.has_dilation = header.size() == 4;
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
      const bool may_be_negative = header[c] == "dilation_m" || header[c] == "shear_force_N";
      if (!may_be_negative && v[c] < 0.0)
        throw fail(line_no, "column " + header[c] + " is " + std::string(f) + "; it may not be negative");
    }
    if (!(v[0] > 0.0)) throw fail(line_no, "normal_load_N is " + std::string(fields[0]) + "; a load must be > 0");
    if (!d.has_curves) {
      if (!d.normal_loads_N.empty() && !(v[0] > d.normal_loads_N.back()))
        throw fail(line_no, "normal_load_N " + std::string(fields[0]) + " does not increase (the row before has " +
                                short_number(d.normal_loads_N.back()) + "); give the loads in increasing order");
      d.normal_loads_N.push_back(v[0]);
      d.peak_shear_force_N.push_back(v[1]);
      continue;
    }
    if (d.curves.empty() || v[0] != d.curves.back().normal_load_N) {
      if (!d.curves.empty() && !(v[0] > d.curves.back().normal_load_N))
        throw fail(line_no, "normal_load_N " + std::string(fields[0]) + " after the curve at " +
                                short_number(d.curves.back().normal_load_N) +
                                " N: the loads do not increase (keep the rows of each load together, loads in "
                                "increasing order)");
      d.curves.push_back({v[0], {}, {}, {}});
    }
    MeasuredCurve& c = d.curves.back();
    if (!c.displacement_m.empty() && v[1] < c.displacement_m.back())
      throw fail(line_no, "displacement_m " + std::string(fields[1]) + " is below the row before's (" +
                              short_number(c.displacement_m.back()) + "): a curve must not go back");
    c.displacement_m.push_back(v[1]);
    c.shear_force_N.push_back(v[2]);
    if (d.has_dilation) c.dilation_m.push_back(v[3]);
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

MeasuredData read_measured(const std::string& path, std::size_t min_loads) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeasuredDataError("cannot read the measured-data file " + path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_measured(text, path, min_loads);
}

}  // namespace dem::io
