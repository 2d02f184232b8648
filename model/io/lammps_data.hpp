#pragma once
// Packings out to other codes, in SI units (LAMMPS `units si`):
// - a LAMMPS data file for atom_style sphere: the Atoms section "id type diameter density x y z" and a
//   Velocities section "id vx vy vz wx wy wz" (LAMMPS manual, read_data; LIGGGHTS' atom_style granular
//   reads the same Atoms columns). Ids count from 1, the atom type is the material index + 1, the
//   density is the particle's mass over its volume, and the box is the particles' bounding box grown
//   by the largest radius and 1 mm on every side (so every atom lies inside it);
// - a CSV of every particle: id (from 0, as in the VTK output), position, radius, contact radius,
//   density, material, velocity and spin.
#include <string>

#include "integrate/system.hpp"

namespace dem::io {

std::string lammps_data(const System& s, const std::string& title);
std::string particles_csv(const System& s);

}  // namespace dem::io
