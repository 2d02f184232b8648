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

#include "experiments/shear_box.hpp"

#include "integrate/system.hpp"

namespace dem::io {

std::string lammps_data(const System& s, const std::string& title);
std::string particles_csv(const System& s);

// Packings back in (`series --sample`): a file of either kind above, told by its extension (.data or
// .csv); the spheres in the order of their ids. Every sphere's density must be `density` (the run's
// material.density, within 1e-9 relative): a packing made of another material is refused. Throws
// ConfigError naming the file, the line and the problem.
Packing read_packing(const std::string& file, double density);

}  // namespace dem::io
