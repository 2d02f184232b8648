#pragma once
// Saves and restores a settled sample (its whole System: particles, walls, bonds, contact and wall
// histories, neighbour list, time) bit for bit, so that a series can reuse it for further loads and
// give exactly the numbers a fresh preparation would; and a shear test in progress, so that a killed
// run resumes bit for bit. Binary, versioned; written atomically (temp file, fsync, rename).
#include <string>

#include "experiments/shear_box.hpp"

namespace dem::io {

// config_text: the resolved configuration the sample was made with (checked on reuse).
void save_sample(const std::string& path, const Sample& sample, const std::string& config_text);
Sample load_sample(const std::string& path, std::string* config_text);

// A checkpoint of a shear test in progress (or finished: phase done), in the same format family.
void save_shear_state(const std::string& path, const ShearTestState& state, const std::string& config_text);
ShearTestState load_shear_state(const std::string& path, std::string* config_text);

}  // namespace dem::io
