#include "walls/walls.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem {

namespace {
Vec3 unit(const Vec3& a) {
  const double l = a.norm();
  if (!(l > 0.0)) throw std::invalid_argument("wall axis must be a non-zero vector");
  return a / l;
}

// Closest-point contact: from sphere centre x to point cp on the surface.
bool from_closest_point(const Vec3& x, const Vec3& cp, double r, WallTouch& out) {
  const Vec3 d = cp - x;
  const double dist2 = d.squaredNorm();
  if (dist2 >= r * r) return false;
  const double dist = std::sqrt(dist2);
  if (dist == 0.0) return false;  // centre exactly on the surface: no defined normal
  out.overlap = r - dist;
  out.n = d / dist;
  return true;
}

// Closest point of the flat ring r_in <= rho <= r_out (r_in = 0: a disc).
Vec3 closest_on_ring(const Wall& w, const Vec3& x) {
  const Vec3 rel = x - w.origin;
  const Vec3 in_plane = rel - w.axis * rel.dot(w.axis);
  const double rho = in_plane.norm();
  if (rho == 0.0) {
    if (w.r_inner == 0.0) return w.origin;
    // on the axis of an annulus: every point of the inner edge is equally close; take a fixed one
    const Vec3 any = (std::abs(w.axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY());
    return w.origin + (any - w.axis * any.dot(w.axis)).normalized() * w.r_inner;
  }
  const double clamped = std::clamp(rho, w.r_inner, w.r_outer);
  return w.origin + in_plane * (clamped / rho);
}

// Closest point of the rectangle less its hole: outside the outer rectangle, the point clamped onto it;
// inside the hole, the nearer of the hole's edges (each coordinate clamped to the hole's sides); else
// the point's projection onto the plane.
Vec3 closest_on_rectangle(const Wall& w, const Vec3& x) {
  const Vec3 rel = x - w.origin;
  const Vec3 v = w.axis.cross(w.u);
  double s = std::clamp(rel.dot(w.u), -w.half_u, w.half_u), t = std::clamp(rel.dot(v), -w.half_v, w.half_v);
  const double gap_u = w.hole_u - std::abs(s), gap_v = w.hole_v - std::abs(t);
  if (gap_u > 0.0 && gap_v > 0.0) {  // in the hole: out to its nearer edge
    if (gap_u <= gap_v)
      s = std::copysign(w.hole_u, s);
    else
      t = std::copysign(w.hole_v, t);
  }
  return w.origin + w.u * s + v * t;
}
}  // namespace

Wall make_plane(std::string name, const Vec3& point, const Vec3& normal, int material) {
  Wall w;
  w.name = std::move(name);
  w.shape = WallShape::plane;
  w.origin = point;
  w.axis = unit(normal);
  w.material = material;
  return w;
}

Wall make_disc(std::string name, const Vec3& centre, const Vec3& normal, double radius, int material) {
  if (!(radius > 0.0)) throw std::invalid_argument("disc radius must be > 0");
  Wall w = make_plane(std::move(name), centre, normal, material);
  w.shape = WallShape::disc;
  w.r_outer = radius;
  return w;
}

Wall make_annulus(std::string name, const Vec3& centre, const Vec3& normal, double r_in, double r_out, int material) {
  if (!(r_in >= 0.0 && r_out > r_in)) throw std::invalid_argument("annulus needs 0 <= r_inner < r_outer");
  Wall w = make_plane(std::move(name), centre, normal, material);
  w.shape = WallShape::annulus;
  w.r_inner = r_in;
  w.r_outer = r_out;
  return w;
}

Wall make_cylinder(std::string name, const Vec3& base_centre, const Vec3& axis, double radius, double height,
                   int material) {
  if (!(radius > 0.0 && height > 0.0)) throw std::invalid_argument("cylinder needs radius > 0 and height > 0");
  Wall w = make_plane(std::move(name), base_centre, axis, material);
  w.shape = WallShape::cylinder_inner;
  w.r_outer = radius;
  w.height = height;
  return w;
}

Wall make_rectangle(std::string name, const Vec3& centre, const Vec3& normal, const Vec3& u, double half_u,
                    double half_v, int material, double hole_u, double hole_v) {
  if (!(half_u > 0.0 && half_v > 0.0 && hole_u >= 0.0 && hole_v >= 0.0 && hole_u < half_u && hole_v < half_v))
    throw std::invalid_argument("rectangle needs half sides > 0 and a hole (>= 0) smaller than them");
  Wall w = make_plane(std::move(name), centre, normal, material);
  w.shape = WallShape::rectangle;
  w.u = unit(u - w.axis * u.dot(w.axis));
  w.half_u = half_u;
  w.half_v = half_v;
  w.hole_u = hole_u;
  w.hole_v = hole_v;
  return w;
}

bool touch(const Wall& w, const Vec3& x, double r, WallTouch& out) {
  switch (w.shape) {
    case WallShape::plane: {
      const double s = (x - w.origin).dot(w.axis);  // signed distance, > 0 on the particles' side
      if (s >= r) return false;
      out.overlap = r - s;
      out.n = -w.axis;
      return true;
    }
    case WallShape::disc:
    case WallShape::annulus:
      return from_closest_point(x, closest_on_ring(w, x), r, out);
    case WallShape::rectangle:
      return from_closest_point(x, closest_on_rectangle(w, x), r, out);
    case WallShape::cylinder_inner: {
      const Vec3 rel = x - w.origin;
      const double axial = rel.dot(w.axis);
      const Vec3 radial = rel - w.axis * axial;
      const double rho = radial.norm();
      if (rho == 0.0) return false;  // on the axis: no defined radial direction
      const Vec3 cp = w.origin + w.axis * std::clamp(axial, 0.0, w.height) + radial * (w.r_outer / rho);
      return from_closest_point(x, cp, r, out);
    }
  }
  return false;
}

}  // namespace dem
