#pragma once
// Dependency-free VTK XML writers for ParaView: particles (.vtp, with radius, diameter, velocity,
// force), bonds as lines with their state, walls as tessellated surfaces, and the .pvd series file.
#include <string>
#include <utility>
#include <vector>

#include "integrate/system.hpp"

namespace dem::io {

void write_particles_vtp(const std::string& path, const System& s);
void write_bonds_vtp(const std::string& path, const System& s);
void write_walls_vtp(const std::string& path, const System& s);
// entries: (time, file name relative to the .pvd)
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries);

}  // namespace dem::io
