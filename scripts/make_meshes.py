#!/usr/bin/env python3
"""Write the shipped test meshes (binary STL) under cases/meshes/:

  icosphere.stl  - the unit sphere as a subdivided icosahedron: 4 midpoint subdivisions of the
                   20 faces (20 * 4^4 = 5120 triangles, 2562 vertices), every vertex projected
                   onto |x| = 1; outward (counter-clockwise seen from outside) triangles.
  ellipsoid.stl  - the same vertices scaled by diag(2, 1, 1): semi-axes 2, 1, 1.

Standard library only. Usage: python3 scripts/make_meshes.py [output folder]
"""
import math
import os
import struct
import sys


def icosphere(levels):
    t = (1.0 + math.sqrt(5.0)) / 2.0
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
             (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]

    def unit(v):
        r = math.sqrt(sum(c * c for c in v))
        return tuple(c / r for c in v)

    verts = [unit(v) for v in verts]
    for _ in range(levels):
        mid = {}

        def midpoint(i, j):
            key = (min(i, j), max(i, j))
            if key not in mid:
                mid[key] = len(verts)
                verts.append(unit(tuple(0.5 * (a + b) for a, b in zip(verts[i], verts[j]))))
            return mid[key]

        new = []
        for a, b, c in faces:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    return verts, faces


def write_stl(path, verts, faces, name):
    with open(path, "wb") as f:
        f.write(name.encode().ljust(80, b"\0")[:80])
        f.write(struct.pack("<I", len(faces)))
        for tri in faces:
            p = [verts[i] for i in tri]
            u = [p[1][k] - p[0][k] for k in range(3)]
            v = [p[2][k] - p[0][k] for k in range(3)]
            n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            r = math.sqrt(sum(c * c for c in n))
            f.write(struct.pack("<3f", *(c / r for c in n)))
            for q in p:
                f.write(struct.pack("<3f", *q))
            f.write(struct.pack("<H", 0))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "cases", "meshes")
    os.makedirs(out, exist_ok=True)
    verts, faces = icosphere(4)
    # every face must be outward: (a x b) . c > 0 for vertices on a sphere about the origin
    for a, b, c in faces:
        pa, pb, pc = verts[a], verts[b], verts[c]
        cr = (pa[1] * pb[2] - pa[2] * pb[1], pa[2] * pb[0] - pa[0] * pb[2],
              pa[0] * pb[1] - pa[1] * pb[0])
        assert sum(cr[k] * pc[k] for k in range(3)) > 0.0
    write_stl(os.path.join(out, "icosphere.stl"), verts, faces,
              "susp icosphere r=1 level 4 (scripts/make_meshes.py)")
    ell = [(2.0 * x, y, z) for x, y, z in verts]
    write_stl(os.path.join(out, "ellipsoid.stl"), ell, faces,
              "susp ellipsoid 2:1:1 level 4 (scripts/make_meshes.py)")
    print(f"{len(faces)} triangles, {len(verts)} vertices -> {out}")


if __name__ == "__main__":
    main()
