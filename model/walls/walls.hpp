#pragma once
// Rigid analytic walls. Each wall is a surface with a closest-point query; a sphere touches it where
// the closest point lies within its radius. Walls use the particles' contact law with the rigid-wall
// limits of the material mixing (docs/theory.md, the contact model). Motion is prescribed (a velocity the rig may change), or,
// for a wall with a mass and a free axis, integrated by the rig.
#include <string>

#include "core/vec.hpp"

namespace dem {

enum class WallShape {
  plane,           // half-space boundary through origin, particles on the +axis side
  disc,            // flat disc of radius r_outer in the plane through origin normal to axis (two-sided)
  annulus,         // flat ring r_inner <= r <= r_outer in that plane (two-sided)
  cylinder_inner,  // lateral surface of radius r_outer around the axis, 0 <= (x-origin).axis <= height
  rectangle,       // flat rectangle |s| <= half_u, |t| <= half_v in the plane through origin normal to axis,
                   // (s, t) along u and axis x u, less the hole |s| < hole_u and |t| < hole_v (two-sided)
};

struct Wall {
  std::string name;
  WallShape shape = WallShape::plane;
  Vec3 origin = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();  // unit
  double r_inner = 0.0, r_outer = 0.0, height = 0.0;
  Vec3 u = Vec3::UnitX();  // rectangle: first in-plane direction (unit, normal to axis)
  double half_u = 0.0, half_v = 0.0, hole_u = 0.0, hole_v = 0.0;  // rectangle: half sides; hole (0 = none)
  Vec3 velocity = Vec3::Zero();  // prescribed translation velocity [m/s]
  int material = 0;
  // Force exerted by the particles on the wall in the last force evaluation [N].
  Vec3 force = Vec3::Zero();
};

Wall make_plane(std::string name, const Vec3& point, const Vec3& normal, int material);
Wall make_disc(std::string name, const Vec3& centre, const Vec3& normal, double radius, int material);
Wall make_annulus(std::string name, const Vec3& centre, const Vec3& normal, double r_in, double r_out, int material);
Wall make_cylinder(std::string name, const Vec3& base_centre, const Vec3& axis, double radius, double height,
                   int material);
// A rectangle centred on centre, normal to normal, sides 2 half_u along u and 2 half_v along normal x u,
// with a rectangular hole of half sides hole_u, hole_v (0, 0 = none): a box's face, plate or rim frame.
Wall make_rectangle(std::string name, const Vec3& centre, const Vec3& normal, const Vec3& u, double half_u,
                    double half_v, int material, double hole_u = 0.0, double hole_v = 0.0);

// Contact geometry of a sphere (centre x, radius r) with a wall: overlap and the unit normal from the
// sphere towards the wall. Returns false when the sphere does not touch the wall.
struct WallTouch {
  double overlap = 0.0;
  Vec3 n = Vec3::UnitZ();
};
bool touch(const Wall& wall, const Vec3& x, double r, WallTouch& out);

}  // namespace dem
