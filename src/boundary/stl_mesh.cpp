#include "boundary/stl_mesh.hpp"

#include "core/printable.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>

namespace sloshsph {

namespace {

std::string point(const Vec<3>& x) { return fmt::format("({:.9g}, {:.9g}, {:.9g})", x[0], x[1], x[2]); }

std::string where(const TriangleMesh& m, std::size_t t) {
  const std::size_t line = t < m.source_line.size() ? m.source_line[t] : 0;
  return line > 0 ? fmt::format("triangle {} (line {})", t + 1, line) : fmt::format("triangle {}", t + 1);
}

// Vertices that are the same point become one.
class Welder {
 public:
  std::size_t index(const Vec<3>& x, std::vector<Vec<3>>& vertices) {
    const std::array<double, 3> key{x[0], x[1], x[2]};
    const auto [it, fresh] = map_.try_emplace(key, vertices.size());
    if (fresh) vertices.push_back(x);
    return it->second;
  }

 private:
  std::map<std::array<double, 3>, std::size_t> map_;
};

TriangleMesh read_binary(const std::string& path, const std::string& bytes, std::uint32_t n) {
  TriangleMesh m;
  Welder weld;
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = bytes.data() + 84 + 50 * std::size_t{t};
    std::array<std::size_t, 3> tri{};
    for (int v = 0; v < 3; ++v) {
      Vec<3> x;
      for (int a = 0; a < 3; ++a) {
        float f;
        std::memcpy(&f, rec + 12 + 12 * v + 4 * a, 4); // little-endian, as the x86 host
        x[a] = f;
      }
      if (!x.allFinite())
        throw MeshError(fmt::format("{}: triangle {}: vertex {} is not finite: {}", path, t + 1, v + 1, point(x)));
      tri[static_cast<std::size_t>(v)] = weld.index(x, m.vertices);
    }
    m.triangles.push_back(tri);
    m.source_line.push_back(0);
  }
  return m;
}

TriangleMesh read_ascii(const std::string& path, const std::string& text) {
  TriangleMesh m;
  Welder weld;
  std::istringstream in(text);
  std::string line;
  std::size_t n_line = 0;
  // The next non-empty line's words.
  auto next = [&](std::vector<std::string>& words) {
    while (std::getline(in, line)) {
      ++n_line;
      std::istringstream ls(line);
      words.assign(std::istream_iterator<std::string>(ls), std::istream_iterator<std::string>());
      if (!words.empty()) return true;
    }
    return false;
  };
  auto fail = [&](const std::string& what) { return MeshError(fmt::format("{}:{}: {}", path, n_line, what)); };
  auto expect = [&](std::vector<std::string>& words, std::initializer_list<const char*> head, const char* what) {
    if (!next(words)) throw MeshError(fmt::format("{}: the file ends where {} was expected", path, what));
    std::size_t k = 0;
    for (const char* h : head)
      if (k >= words.size() || words[k++] != h)
        throw fail(fmt::format("expected {}, found '{}'", what, printable(line)));
  };
  auto number = [&](const std::string& w) {
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end != '\0' || !std::isfinite(v))
      throw fail(fmt::format("'{}' is not a finite number", printable(w)));
    return v;
  };
  std::vector<std::string> w;
  expect(w, {"solid"}, "'solid <name>'");
  while (true) {
    if (!next(w)) throw MeshError(fmt::format("{}: the file ends before 'endsolid'", path));
    if (w[0] == "endsolid") break;
    if (w.size() != 5 || w[0] != "facet" || w[1] != "normal")
      throw fail(fmt::format("expected 'facet normal nx ny nz' or 'endsolid', found '{}'", printable(line)));
    const std::size_t facet_line = n_line;
    expect(w, {"outer", "loop"}, "'outer loop'");
    std::array<std::size_t, 3> tri{};
    for (std::size_t v = 0; v < 3; ++v) {
      expect(w, {"vertex"}, "'vertex x y z'");
      if (w.size() != 4) throw fail(fmt::format("expected 'vertex x y z', found '{}'", printable(line)));
      tri[v] = weld.index(Vec<3>(number(w[1]), number(w[2]), number(w[3])), m.vertices);
    }
    expect(w, {"endloop"}, "'endloop'");
    expect(w, {"endfacet"}, "'endfacet'");
    m.triangles.push_back(tri);
    m.source_line.push_back(facet_line);
  }
  return m;
}

} // namespace

double TriangleMesh::volume() const {
  double v = 0;
  for (const auto& t : triangles) v += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  return v / 6.0;
}

void TriangleMesh::bounds(Vec<3>& lo, Vec<3>& hi) const {
  lo = Vec<3>::Constant(INFINITY);
  hi = Vec<3>::Constant(-INFINITY);
  for (const Vec<3>& x : vertices) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
}

double TriangleMesh::winding_number(const Vec<3>& x) const {
  double omega = 0;
  for (const auto& t : triangles) {
    const Vec<3> a = vertices[t[0]] - x, b = vertices[t[1]] - x, c = vertices[t[2]] - x;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    omega += 2.0 * std::atan2(num, den);
  }
  return omega / (4.0 * std::numbers::pi);
}

void check_closed_mesh(const TriangleMesh& m, const std::string& name) {
  if (m.triangles.empty()) throw MeshError(fmt::format("{}: no triangles", name));
  Vec<3> lo, hi;
  m.bounds(lo, hi);
  const double scale2 = (hi - lo).squaredNorm();
  // Degenerate triangles: a repeated vertex, or an area below 1e-12 of the mesh's size squared.
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& v = m.triangles[t];
    const Vec<3>&a = m.vertices[v[0]], &b = m.vertices[v[1]], &c = m.vertices[v[2]];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2] || (b - a).cross(c - a).norm() <= 1e-12 * scale2)
      throw MeshError(fmt::format("{}: {} is degenerate (its vertices {}, {}, {} are repeated or on one line)", name,
                                  where(m, t), point(a), point(b), point(c)));
  }
  // Every edge: the triangles that run along it, and in which direction.
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::pair<std::size_t, bool>>> edges;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::size_t a = m.triangles[t][static_cast<std::size_t>(k)];
      const std::size_t b = m.triangles[t][static_cast<std::size_t>((k + 1) % 3)];
      edges[{std::min(a, b), std::max(a, b)}].push_back({t, a < b});
    }
  for (const auto& [e, users] : edges) {
    const std::string edge =
        fmt::format("the edge from {} to {}", point(m.vertices[e.first]), point(m.vertices[e.second]));
    if (users.size() == 1)
      throw MeshError(
          fmt::format("{}: the mesh is not closed: {} belongs to {} only", name, edge, where(m, users[0].first)));
    if (users.size() > 2) {
      std::string list;
      for (const auto& u : users) list += (list.empty() ? "" : ", ") + where(m, u.first);
      throw MeshError(
          fmt::format("{}: {} is shared by {} triangles ({}): a wall must be a closed surface that "
                      "touches itself nowhere",
                      name, edge, users.size(), list));
    }
    if (users[0].second == users[1].second)
      throw MeshError(
          fmt::format("{}: {} and {} run along {} in the same direction: one of them is flipped (the "
                      "vertices of every triangle must go counter-clockwise seen from outside)",
                      name, where(m, users[0].first), where(m, users[1].first), edge));
  }
  const double v = m.volume();
  if (!(v > 0))
    throw MeshError(
        fmt::format("{}: the normals point inward (the enclosed volume is {:.6g} m^3): reverse the vertex "
                    "order of every triangle",
                    name, v));
}

TriangleMesh read_stl(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw MeshError(fmt::format("{}: cannot open the STL file", printable(path)));
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  TriangleMesh m;
  std::uint32_t n = 0;
  if (bytes.size() >= 84) std::memcpy(&n, bytes.data() + 80, 4);
  const std::size_t first = bytes.find_first_not_of(" \t\r\n");
  if (bytes.size() >= 84 && bytes.size() == 84 + 50 * std::size_t{n}) // binary (its header may say "solid" too)
    m = read_binary(path, bytes, n);
  else if (first != std::string::npos && bytes.compare(first, 5, "solid") == 0) m = read_ascii(path, bytes);
  else
    throw MeshError(
        fmt::format("{}: not an STL file: neither ASCII (starting with 'solid') nor binary (84 + 50 n "
                    "bytes for the n = {} triangles its header gives; the file has {})",
                    path, n, bytes.size()));
  check_closed_mesh(m, path);
  return m;
}

} // namespace sloshsph
