#!/usr/bin/env python3
"""Writes scenes/corner_cube.gltf + .bin: a solid glass corner-cube retroreflector (docs/trace.md).

A right tetrahedron of n = 1.5 glass (KHR_materials_transmission, KHR_materials_ior,
KHR_materials_volume: a medium), edge 0.1 m along +x, +y, +z from its corner at the origin;
the entrance face x + y + z = 0.1 faces (1, 1, 1). A ray entering that face along -(1, 1, 1)
meets the three faces x = 0, y = 0, z = 0 at 54.74 degrees (beyond the critical angle
41.81 degrees: three total internal reflections) and leaves antiparallel to itself. A camera
looks at the entrance face, over a dark grey floor 2 cm below the corner (a lossless
object alone in the uniform white environment, the scene's light, would be invisible).
Uses the builder of tools/make_optics_scenes.py.  Usage: python3 tools/make_corner_cube.py [out_dir]"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_optics_scenes import Scene, cross, norm, quad, sub  # noqa: E402


def tetra(a):
    o, x, y, z = [0.0, 0.0, 0.0], [a, 0.0, 0.0], [0.0, a, 0.0], [0.0, 0.0, a]
    faces = [[x, y, z], [o, z, y], [o, x, z], [o, y, x]]   # counter-clockwise seen from outside
    pos, nrm, idx = [], [], []
    for f in faces:
        n = norm(cross(sub(f[1], f[0]), sub(f[2], f[0])))
        base = len(pos)
        pos += f
        nrm += [n] * 3
        idx += [base, base + 1, base + 2]
    return pos, nrm, idx


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "scenes")
    s = Scene("corner_cube", "A solid glass (n = 1.5) corner-cube retroreflector, edge 0.1 m: three total "
              "internal reflections send a ray back antiparallel (render trace, docs/trace.md).")
    s.g["asset"]["generator"] = "gjpt tools/make_corner_cube.py"
    glass = s.material("corner_cube_glass", base=(1, 1, 1), roughness=0.0, ext={
        "KHR_materials_transmission": {"transmissionFactor": 1.0},
        "KHR_materials_ior": {"ior": 1.5},
        "KHR_materials_volume": {"thicknessFactor": 0.05}})
    s.add("corner_cube", tetra(0.1), glass)
    floor = s.material("floor", base=(0.15, 0.15, 0.15), roughness=1.0)
    s.add("floor", quad([0.05, -0.02, 0.05], [0, 0, 0.6], [0.6, 0, 0]), floor)   # normal +y
    s.camera([0.25, 0.22, 0.28], [0.033, 0.033, 0.033], 30, aspect=1.0)
    s.write(out)


if __name__ == "__main__":
    main()
