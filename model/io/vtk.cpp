#include "io/vtk.hpp"

#include <cmath>
#include <sstream>

#include "io/shear_config.hpp"

namespace dem::io {

namespace {
void header(std::ostringstream& o) {
  o.precision(9);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
}
void footer(std::ostringstream& o) { o << "</PolyData>\n</VTKFile>\n"; }
void vec_array(std::ostringstream& o, const char* name, const std::vector<Vec3>& v) {
  o << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3& a : v) o << a.x() << ' ' << a.y() << ' ' << a.z() << '\n';
  o << "</DataArray>\n";
}
template <class T>
void scalar_array(std::ostringstream& o, const char* name, const char* type, const std::vector<T>& v) {
  o << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (const T& a : v) o << a << '\n';
  o << "</DataArray>\n";
}
void points(std::ostringstream& o, const std::vector<Vec3>& x) {
  o << "<Points>\n";
  vec_array(o, "Points", x);
  o << "</Points>\n";
}
void cells(std::ostringstream& o, const char* kind, const std::vector<std::vector<std::size_t>>& c) {
  o << "<" << kind << ">\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& cell : c)
    for (std::size_t k : cell) o << k << ' ';
  o << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::size_t off = 0;
  for (const auto& cell : c) o << (off += cell.size()) << ' ';
  o << "\n</DataArray>\n</" << kind << ">\n";
}
// An orthonormal pair spanning the plane normal to a.
std::pair<Vec3, Vec3> basis(const Vec3& a) {
  const Vec3 t = (std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY());
  const Vec3 u = (t - a * a.dot(t)).normalized();
  return {u, a.cross(u)};
}
}  // namespace

void write_particles_vtp(const std::string& path, const System& s) {
  const Particles& p = s.particles;
  std::ostringstream o;
  header(o);
  o << "<Piece NumberOfPoints=\"" << p.size() << "\" NumberOfVerts=\"" << p.size() << "\">\n<PointData>\n";
  std::vector<double> d(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) d[i] = 2.0 * p.radius[i];
  scalar_array(o, "radius", "Float64", p.radius);
  scalar_array(o, "diameter", "Float64", d);
  vec_array(o, "velocity", p.v);
  vec_array(o, "spin", p.w);
  vec_array(o, "force", p.f);
  o << "</PointData>\n";
  points(o, p.x);
  std::vector<std::vector<std::size_t>> verts(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) verts[i] = {i};
  cells(o, "Verts", verts);
  o << "</Piece>\n";
  footer(o);
  write_atomic(path, o.str());
}

void write_bonds_vtp(const std::string& path, const System& s) {
  const BondStore& b = s.bonds;
  std::ostringstream o;
  header(o);
  std::vector<std::vector<std::size_t>> lines;
  std::vector<int> intact;
  std::vector<double> tension, shear;
  for (std::size_t k = 0; k < b.size(); ++k) {
    lines.push_back({b.pair[k].i, b.pair[k].j});
    intact.push_back(b.intact[k]);
    tension.push_back(b.tension[k]);
    shear.push_back(b.shear[k].norm());
  }
  o << "<Piece NumberOfPoints=\"" << s.particles.size() << "\" NumberOfLines=\"" << lines.size() << "\">\n<CellData>\n";
  scalar_array(o, "intact", "Int32", intact);
  scalar_array(o, "tension_N", "Float64", tension);
  scalar_array(o, "shear_N", "Float64", shear);
  o << "</CellData>\n";
  points(o, s.particles.x);
  cells(o, "Lines", lines);
  o << "</Piece>\n";
  footer(o);
  write_atomic(path, o.str());
}

void write_walls_vtp(const std::string& path, const System& s) {
  constexpr int seg = 48;
  std::vector<Vec3> pts;
  std::vector<std::vector<std::size_t>> polys;
  std::vector<int> wall_id;
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const Wall& wall = s.walls[w];
    const auto uv = basis(wall.axis);  // (a named pair, not a structured binding: clang 14 cannot capture those)
    const Vec3 u = uv.first, v = uv.second;
    auto ring = [&](double r, double h) {
      const std::size_t first = pts.size();
      for (int k = 0; k < seg; ++k) {
        const double a = 2.0 * pi * k / seg;
        pts.push_back(wall.origin + wall.axis * h + (u * std::cos(a) + v * std::sin(a)) * r);
      }
      return first;
    };
    auto band = [&](std::size_t a, std::size_t b) {
      for (int k = 0; k < seg; ++k) {
        polys.push_back({a + k, a + (k + 1) % seg, b + (k + 1) % seg, b + k});
        wall_id.push_back(static_cast<int>(w));
      }
    };
    switch (wall.shape) {
      case WallShape::plane: {  // a square patch of 0.1 m around the origin
        const std::size_t f = pts.size();
        for (auto [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) pts.push_back(wall.origin + (u * a + v * b) * 0.05);
        polys.push_back({f, f + 1, f + 2, f + 3});
        wall_id.push_back(static_cast<int>(w));
        break;
      }
      case WallShape::disc: {
        const std::size_t a = ring(wall.r_outer, 0.0);
        std::vector<std::size_t> poly;
        for (int k = 0; k < seg; ++k) poly.push_back(a + k);
        polys.push_back(poly);
        wall_id.push_back(static_cast<int>(w));
        break;
      }
      case WallShape::annulus: band(ring(wall.r_inner, 0.0), ring(wall.r_outer, 0.0)); break;
      case WallShape::cylinder_inner: band(ring(wall.r_outer, 0.0), ring(wall.r_outer, wall.height)); break;
    }
  }
  std::ostringstream o;
  header(o);
  o << "<Piece NumberOfPoints=\"" << pts.size() << "\" NumberOfPolys=\"" << polys.size() << "\">\n<CellData>\n";
  scalar_array(o, "wall", "Int32", wall_id);
  o << "</CellData>\n";
  points(o, pts);
  cells(o, "Polys", polys);
  o << "</Piece>\n";
  footer(o);
  write_atomic(path, o.str());
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries) {
  std::ostringstream o;
  o.precision(9);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, f] : entries) o << "<DataSet timestep=\"" << t << "\" file=\"" << f << "\"/>\n";
  o << "</Collection>\n</VTKFile>\n";
  write_atomic(path, o.str());
}

}  // namespace dem::io
