#pragma once
// Saves and restores a settled sample (its whole System: particles, walls, bonds, contact and wall
// histories, neighbour list, time) bit for bit, so that a series can reuse it for further loads and
// give exactly the numbers a fresh preparation would. Binary, versioned; written atomically.
#include <string>

#include "experiments/shear_box.hpp"

namespace dem::io {

// config_text: the resolved configuration the sample was made with (checked on reuse).
void save_sample(const std::string& path, const Sample& sample, const std::string& config_text);
Sample load_sample(const std::string& path, std::string* config_text);

}  // namespace dem::io
