#pragma once
// A minimal CSV reader for the tests: a header line of names, then numeric rows.
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace validation {
inline std::map<std::string, std::vector<double>> read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string n;
    while (std::getline(ss, n, ',')) names.push_back(n);
  }
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string v;
    for (std::size_t k = 0; k < names.size() && std::getline(ss, v, ','); ++k) cols[names[k]].push_back(std::stod(v));
  }
  return cols;
}
}  // namespace validation
