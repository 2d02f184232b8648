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

// The same states as bytes (for messages between processes, cluster/mpi_backend.hpp); `origin` names
// where the bytes came from in the errors. The bytes carry the same header and CRC-32 as the files.
std::string encode_sample(const Sample& sample, const std::string& config_text);
Sample decode_sample(std::string bytes, const std::string& origin, std::string* config_text);
std::string encode_shear_state(const ShearTestState& state, const std::string& config_text);
ShearTestState decode_shear_state(std::string bytes, const std::string& origin, std::string* config_text);
// A shear box's configuration, bit for bit (unchecked: the sender's configuration was checked).
std::string encode_config(const ShearBoxConfig& c);
ShearBoxConfig decode_config(std::string bytes, const std::string& origin);

}  // namespace dem::io
