#pragma once
// A tank's wall as a closed triangle mesh read from an STL file (ASCII or binary; issue 55). The
// mesh is refused, with a message that says where, unless it bounds a volume: no degenerate
// triangle, every edge shared by exactly two triangles that run along it in opposite directions
// (closed and consistently oriented), and the normals outward (a positive enclosed volume).
// Vertices that are the same point (bit for bit, as STL writers repeat them) are one vertex.
// What it gives a TankGeometry: the enclosed volume, the bounding box, and an inside test
// (the winding number, exact for a closed mesh whatever its shape).
#include "core/types.hpp"

#include <Eigen/Geometry> // cross

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace sloshsph {

// A bad STL file or mesh: the message names the file and where (line, triangle, edge).
struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct TriangleMesh {
  std::vector<Vec<3>> vertices;
  std::vector<std::array<std::size_t, 3>> triangles; // counter-clockwise seen from outside
  std::vector<std::size_t> source_line;              // each triangle's line in an ASCII file (0: binary)

  double volume() const; // m^3, > 0 for outward normals
  void bounds(Vec<3>& lo, Vec<3>& hi) const;
  // The winding number of the closed mesh around x: 1 inside, 0 outside (van Oosterom and
  // Strackee's solid angle of each triangle, summed over 4 pi); points on the wall give 1/2.
  double winding_number(const Vec<3>& x) const;
};

// Reads and checks path; throws MeshError naming the file and the place of the first problem.
TriangleMesh read_stl(const std::string& path);

// The checks of read_stl on a mesh built in memory (name: what the messages call it).
void check_closed_mesh(const TriangleMesh& mesh, const std::string& name);

} // namespace sloshsph
