#include "io/vtk.hpp"

#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "io/shear_config.hpp"

namespace dem::io {

namespace {
// A VTK XML PolyData file whose arrays are appended in binary and zlib-compressed (VTK's "XML File
// Formats": format="appended", header_type="UInt64", compressor="vtkZLibDataCompressor"). Each array
// is a header [number of blocks, block size, size of the last block if partial (else 0), compressed
// size of each block] of UInt64 followed by the blocks, each compressed on its own as VTK does.
class PolyData {
 public:
  static constexpr std::size_t block = 32768;  // VTK's default block size [bytes]

  explicit PolyData(std::string counts) {
    xml_ << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
            "header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n<PolyData>\n<Piece "
         << counts << ">\n";
  }
  void open(const char* section) { xml_ << "<" << section << ">\n"; }
  void close(const char* section) { xml_ << "</" << section << ">\n"; }
  void array(const char* name, const std::vector<double>& v, int components = 1) {
    add(name, "Float64", components, v.data(), v.size() * sizeof(double));
  }
  void array(const char* name, const std::vector<std::int32_t>& v) { add(name, "Int32", 1, v.data(), v.size() * 4); }
  void array(const char* name, const std::vector<std::int64_t>& v) { add(name, "Int64", 1, v.data(), v.size() * 8); }
  void vectors(const char* name, const std::vector<Vec3>& v) {
    std::vector<double> flat;
    flat.reserve(3 * v.size());
    for (const Vec3& a : v) flat.insert(flat.end(), {a.x(), a.y(), a.z()});
    array(name, flat, 3);
  }
  // Cells (Verts, Lines, Polys) as connectivity and offsets.
  void cells(const char* kind, const std::vector<std::vector<std::int64_t>>& c) {
    std::vector<std::int64_t> connectivity, offsets;
    for (const auto& cell : c) {
      connectivity.insert(connectivity.end(), cell.begin(), cell.end());
      offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    }
    open(kind);
    array("connectivity", connectivity);
    array("offsets", offsets);
    close(kind);
  }
  void write(const std::string& path) {
    xml_ << "</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
    std::string file = xml_.str();
    file += appended_;
    file += "\n</AppendedData>\n</VTKFile>\n";
    write_atomic(path, file);
  }

 private:
  void add(const char* name, const char* type, int components, const void* data, std::size_t bytes) {
    xml_ << "<DataArray type=\"" << type << "\" Name=\"" << name << "\"";
    if (components > 1) xml_ << " NumberOfComponents=\"" << components << "\"";
    xml_ << " format=\"appended\" offset=\"" << appended_.size() << "\"/>\n";
    const std::size_t blocks = (bytes + block - 1) / block;
    std::vector<std::uint64_t> header{blocks, block, bytes % block};
    std::string body;
    const auto* src = static_cast<const Bytef*>(data);
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t n = std::min(block, bytes - b * block);
      uLongf size = compressBound(static_cast<uLong>(n));
      std::string out(size, '\0');
      if (compress2(reinterpret_cast<Bytef*>(out.data()), &size, src + b * block, static_cast<uLong>(n),
                    Z_DEFAULT_COMPRESSION) != Z_OK)
        throw std::runtime_error("VTK output: zlib could not compress the array " + std::string(name));
      header.push_back(size);
      body.append(out.data(), size);
    }
    appended_.append(reinterpret_cast<const char*>(header.data()), header.size() * sizeof(std::uint64_t));
    appended_ += body;
  }
  std::ostringstream xml_;
  std::string appended_;
};

std::string counts(std::size_t points, const char* cells, std::size_t n) {
  return "NumberOfPoints=\"" + std::to_string(points) + "\" " + cells + "=\"" + std::to_string(n) + "\"";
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
  const std::size_t n = p.size();
  PolyData o(counts(n, "NumberOfVerts", n));
  std::vector<double> d(n);
  std::vector<std::int64_t> id(n);
  std::vector<std::vector<std::int64_t>> verts(n);
  for (std::size_t i = 0; i < n; ++i) {
    d[i] = 2.0 * p.radius[i];
    id[i] = static_cast<std::int64_t>(i);
    verts[i] = {id[i]};
  }
  o.open("PointData");
  o.array("id", id);
  o.array("radius", p.radius);
  o.array("diameter", d);
  o.vectors("velocity", p.v);
  o.vectors("spin", p.w);
  o.vectors("force", p.f);
  o.close("PointData");
  o.open("Points");
  o.vectors("Points", p.x);
  o.close("Points");
  o.cells("Verts", verts);
  o.write(path);
}

void write_bonds_vtp(const std::string& path, const System& s) {
  const BondStore& b = s.bonds;
  std::vector<std::vector<std::int64_t>> lines;
  std::vector<std::int32_t> intact;
  std::vector<double> tension, shear;
  for (std::size_t k = 0; k < b.size(); ++k) {
    lines.push_back({b.pair[k].i, b.pair[k].j});
    intact.push_back(b.intact[k]);
    tension.push_back(b.tension[k]);
    shear.push_back(b.shear[k].norm());
  }
  PolyData o(counts(s.particles.size(), "NumberOfLines", lines.size()));
  o.open("CellData");
  o.array("intact", intact);
  o.array("tension_N", tension);
  o.array("shear_N", shear);
  o.close("CellData");
  o.open("Points");
  o.vectors("Points", s.particles.x);
  o.close("Points");
  o.cells("Lines", lines);
  o.write(path);
}

void write_walls_vtp(const std::string& path, const System& s) {
  constexpr int seg = 48;
  std::vector<Vec3> pts;
  std::vector<std::vector<std::int64_t>> polys;
  std::vector<std::int32_t> wall_id;
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const Wall& wall = s.walls[w];
    const auto uv = basis(wall.axis);  // (a named pair, not a structured binding: clang 14 cannot capture those)
    const Vec3 u = uv.first, v = uv.second;
    auto ring = [&](double r, double h) {
      const auto first = static_cast<std::int64_t>(pts.size());
      for (int k = 0; k < seg; ++k) {
        const double a = 2.0 * pi * k / seg;
        pts.push_back(wall.origin + wall.axis * h + (u * std::cos(a) + v * std::sin(a)) * r);
      }
      return first;
    };
    auto band = [&](std::int64_t a, std::int64_t b) {
      for (int k = 0; k < seg; ++k) {
        polys.push_back({a + k, a + (k + 1) % seg, b + (k + 1) % seg, b + k});
        wall_id.push_back(static_cast<std::int32_t>(w));
      }
    };
    switch (wall.shape) {
      case WallShape::plane: {  // a square patch of 0.1 m around the origin
        const auto f = static_cast<std::int64_t>(pts.size());
        for (auto [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) pts.push_back(wall.origin + (u * a + v * b) * 0.05);
        polys.push_back({f, f + 1, f + 2, f + 3});
        wall_id.push_back(static_cast<std::int32_t>(w));
        break;
      }
      case WallShape::disc: {
        const auto a = ring(wall.r_outer, 0.0);
        std::vector<std::int64_t> poly;
        for (int k = 0; k < seg; ++k) poly.push_back(a + k);
        polys.push_back(poly);
        wall_id.push_back(static_cast<std::int32_t>(w));
        break;
      }
      case WallShape::annulus: band(ring(wall.r_inner, 0.0), ring(wall.r_outer, 0.0)); break;
      case WallShape::cylinder_inner: band(ring(wall.r_outer, 0.0), ring(wall.r_outer, wall.height)); break;
      case WallShape::rectangle: {  // the outer rectangle, and the frame around the hole as four quads
        const Vec3 ru = wall.u, rv = wall.axis.cross(wall.u);
        auto corners = [&](double a, double b) {
          const auto f = static_cast<std::int64_t>(pts.size());
          for (auto [i, j] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) pts.push_back(wall.origin + ru * (i * a) + rv * (j * b));
          return f;
        };
        const auto outer = corners(wall.half_u, wall.half_v);
        if (wall.hole_u > 0.0 && wall.hole_v > 0.0) {
          const auto inner = corners(wall.hole_u, wall.hole_v);
          for (int k = 0; k < 4; ++k) {
            polys.push_back({outer + k, outer + (k + 1) % 4, inner + (k + 1) % 4, inner + k});
            wall_id.push_back(static_cast<std::int32_t>(w));
          }
        } else {
          polys.push_back({outer, outer + 1, outer + 2, outer + 3});
          wall_id.push_back(static_cast<std::int32_t>(w));
        }
        break;
      }
    }
  }
  PolyData o(counts(pts.size(), "NumberOfPolys", polys.size()));
  o.open("CellData");
  o.array("wall", wall_id);
  o.close("CellData");
  o.open("Points");
  o.vectors("Points", pts);
  o.close("Points");
  o.cells("Polys", polys);
  o.write(path);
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
