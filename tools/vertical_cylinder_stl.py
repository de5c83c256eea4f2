#!/usr/bin/python3
"""An ASCII STL of a vertical circular cylinder (a prism of many sides) for tank.shape = "mesh".

    /usr/bin/python3 tools/vertical_cylinder_stl.py OUT.stl --centre X Y --radius R --height H [--sides 96]

The side is `sides` rectangles (two triangles each) between z = 0 and z = H, the bottom and the lid
fans of triangles about the axis, all normals outward, so the mesh is closed as sloshsph requires.
Inscribed polygon: its flats are 1 - cos(pi / sides) of R inside the circle (5e-4 R at 96 sides).
"""
import argparse
import math


def facets(cx, cy, R, H, n):
    ring = [(cx + R * math.cos(2 * math.pi * k / n), cy + R * math.sin(2 * math.pi * k / n)) for k in range(n)]
    for k in range(n):
        (x0, y0), (x1, y1) = ring[k], ring[(k + 1) % n]
        a = math.pi * (2 * k + 1) / n
        nrm = (math.cos(a), math.sin(a), 0.0)
        # Counter-clockwise seen from outside: outward normal.
        yield nrm, [(x0, y0, 0.0), (x1, y1, 0.0), (x1, y1, H)]
        yield nrm, [(x0, y0, 0.0), (x1, y1, H), (x0, y0, H)]
        yield (0.0, 0.0, -1.0), [(cx, cy, 0.0), (x1, y1, 0.0), (x0, y0, 0.0)]
        yield (0.0, 0.0, 1.0), [(cx, cy, H), (x0, y0, H), (x1, y1, H)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--centre", type=float, nargs=2, required=True)
    ap.add_argument("--radius", type=float, required=True)
    ap.add_argument("--height", type=float, required=True)
    ap.add_argument("--sides", type=int, default=96)
    a = ap.parse_args(argv)
    if a.sides < 3 or not a.radius > 0 or not a.height > 0:
        ap.error("need --sides >= 3 and a positive --radius and --height")
    lines = ["solid vertical_cylinder"]
    for nrm, tri in facets(*a.centre, a.radius, a.height, a.sides):
        lines.append("  facet normal {:.9g} {:.9g} {:.9g}".format(*nrm))
        lines.append("    outer loop")
        lines += ["      vertex {:.9g} {:.9g} {:.9g}".format(*v) for v in tri]
        lines += ["    endloop", "  endfacet"]
    lines.append("endsolid vertical_cylinder")
    with open(a.out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
