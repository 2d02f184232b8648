#pragma once
// Vector algebra for the whole model: Eigen 3-vectors (unaligned, so std::vector<Vec3> is a flat
// array of 3 doubles per entry) and the few geometric helpers the contact and bond laws share.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "core/small_turn.hpp"

namespace dem {

using Vec3 = Eigen::Matrix<double, 3, 1, Eigen::DontAlign>;
using Mat3 = Eigen::Matrix3d;

inline constexpr double pi = 3.14159265358979323846;

// Rotation about the unit axis k by the angle a (Rodrigues' formula):
//   R v = v cos a + (k x v) sin a + k (k . v)(1 - cos a),
// with cos a and sin a computed once (turn_cos_sin) for every vector turned by the same rotation.
struct AxisRotation {
  Vec3 k;
  double c, s;
  AxisRotation(const Vec3& axis, double a) : AxisRotation(axis, turn_cos_sin(a)) {}
  AxisRotation(const Vec3& axis, CosSin cs) : k(axis), c(cs.c), s(cs.s) {}
  Vec3 operator()(const Vec3& v) const { return v * c + k.cross(v) * s + k * (k.dot(v) * (1.0 - c)); }
};

// Put a vector that should lie in the plane normal to n back into that plane, keeping its length.
// Used for tangential histories and bond shear forces / bending moments after the normal turned.
inline Vec3 into_tangent_plane(const Vec3& v, const Vec3& n) {
  const double len2 = v.squaredNorm();
  if (len2 == 0.0) return v;
  Vec3 p = v - n * n.dot(v);
  const double plen2 = p.squaredNorm();
  if (plen2 == 0.0) return Vec3::Zero();
  return p * std::sqrt(len2 / plen2);
}

}  // namespace dem
