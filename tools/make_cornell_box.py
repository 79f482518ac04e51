#!/usr/bin/env python3
"""Writes scenes/cornell_box.gltf + scenes/cornell_box.bin, gjpt's default scene.

The Cornell box of Mitsuba 3's built-in mi.cornell_box(), triangulated, as described
in the benchmark notes (shared/bench/SCENES.md, "Scene A"): a [-1,1]^3 box open towards
+z, white floor/ceiling/back wall, red wall at x = -1, green wall at x = +1, two rotated
white boxes, a 0.46 x 0.38 emitting quad just under the ceiling, camera at (0, 0, 3.9)
looking down -z with a 39.3077 degree vertical field of view.

Every shape is a unit rectangle ([-1,1]^2 at z = 0, normal +z) or unit cube ([-1,1]^3)
placed by a translate * rotate * scale transform, as mi.cornell_box() places them; the
transforms are baked into the vertices (mesh nodes carry no transform). Rectangles become
2 triangles, cubes 12 (36 triangles in all). Winding is counter-clockwise seen from the
side the NORMAL points to. TEXCOORD_0 = (u, 1 - v) of the shape's (u, v).

Materials: Lambertian (metallicFactor 0, roughnessFactor 1, KHR_materials_specular
specularFactor 0, so exactly baseColor / pi). Light: emissiveFactor x
KHR_materials_emissive_strength = radiance (18.387, 13.9873, 6.75357).

Standard library only. Usage:
    python3 tools/make_cornell_box.py [--out DIR] [--check REFERENCE.gltf]
--check compares the generated vertices with another glTF of the same scene (e.g. the
benchmark's cornell.gltf) and prints the largest difference.
"""
import argparse
import json
import math
import os
import struct
import sys

WHITE = (0.885809, 0.698859, 0.666422)
RED = (0.570068, 0.0430135, 0.0443706)
GREEN = (0.105421, 0.37798, 0.076425)
LIGHT_RADIANCE = (18.387, 13.9873, 6.75357)
YFOV_DEG = 39.3077

# Unit rectangle: corners with (u, v), normal +z.
RECT = [((-1, -1, 0), (0, 0)), ((1, -1, 0), (1, 0)), ((1, 1, 0), (1, 1)), ((-1, 1, 0), (0, 1))]
RECT_NORMAL = (0, 0, 1)

# Unit cube: six faces (-x, +x, -y, +y, -z, +z), each four corners counter-clockwise
# seen from outside, with the rectangle's (u, v) = (0,0), (1,0), (1,1), (0,1).
CUBE_FACES = [
    ((-1, 0, 0), [(-1, -1, 1), (-1, 1, 1), (-1, 1, -1), (-1, -1, -1)]),
    ((1, 0, 0), [(1, -1, -1), (1, 1, -1), (1, 1, 1), (1, -1, 1)]),
    ((0, -1, 0), [(1, -1, -1), (1, -1, 1), (-1, -1, 1), (-1, -1, -1)]),
    ((0, 1, 0), [(-1, 1, -1), (-1, 1, 1), (1, 1, 1), (1, 1, -1)]),
    ((0, 0, -1), [(-1, 1, -1), (1, 1, -1), (1, -1, -1), (-1, -1, -1)]),
    ((0, 0, 1), [(-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)]),
]
QUAD_UV = [(0, 0), (1, 0), (1, 1), (0, 1)]
QUAD_TRIS = [0, 1, 2, 0, 2, 3]


def rotation(axis, deg):
    """3x3 right-handed rotation about a unit axis (Rodrigues)."""
    x, y, z = axis
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    t = 1 - c
    return [[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c]]


def clean(v):
    """Drops the 1e-17 residues of cos(90 deg) so that axis-aligned values are exact."""
    return tuple(0.0 if abs(c) < 1e-12 else c for c in v)


def transform(translate=(0, 0, 0), axis=(1, 0, 0), deg=0.0, scale=(1, 1, 1)):
    """(point map, normal map) of T * R * S."""
    r = rotation(axis, deg)

    def point(p):
        q = [p[i] * scale[i] for i in range(3)]
        return clean(sum(r[i][k] * q[k] for k in range(3)) + translate[i] for i in range(3))

    def normal(n):
        q = [n[i] / scale[i] for i in range(3)]  # inverse transpose of R * S = R * S^-1
        v = [sum(r[i][k] * q[k] for k in range(3)) for i in range(3)]
        length = math.sqrt(sum(c * c for c in v))
        return clean(c / length for c in v)
    return point, normal


def rectangle(xf):
    point, normal = xf
    n = normal(RECT_NORMAL)
    verts = [(point(p), n, (uv[0], 1.0 - uv[1])) for p, uv in RECT]
    return verts, list(QUAD_TRIS)


def cube(xf):
    point, normal = xf
    verts, idx = [], []
    for n, corners in CUBE_FACES:
        base = len(verts)
        wn = normal(n)
        verts += [(point(p), wn, (uv[0], 1.0 - uv[1])) for p, uv in zip(corners, QUAD_UV)]
        idx += [base + i for i in QUAD_TRIS]
    return verts, idx


def shapes():
    """(name, material index, (vertices, indices)), mi.cornell_box()'s placement."""
    return [
        ("floor", 0, rectangle(transform((0, -1, 0), (1, 0, 0), -90))),
        ("ceiling", 0, rectangle(transform((0, 1, 0), (1, 0, 0), 90))),
        ("back", 0, rectangle(transform((0, 0, -1)))),
        ("green-wall", 2, rectangle(transform((1, 0, 0), (0, 1, 0), -90))),
        ("red-wall", 1, rectangle(transform((-1, 0, 0), (0, 1, 0), 90))),
        ("small-box", 0, cube(transform((0.335, -0.7, 0.38), (0, 1, 0), -17, (0.3, 0.3, 0.3)))),
        ("large-box", 0, cube(transform((-0.33, -0.4, -0.28), (0, 1, 0), 18.25, (0.3, 0.61, 0.3)))),
        ("light", 3, rectangle(transform((0, 0.99, 0.01), (1, 0, 0), 90, (0.23, 0.19, 0.19)))),
    ]


def material(name, rgb, emissive=None):
    m = {"name": name, "doubleSided": False,
         "pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [1.0], "metallicFactor": 0.0,
                                  "roughnessFactor": 1.0},
         "extensions": {"KHR_materials_specular": {"specularFactor": 0.0}}}
    if emissive:
        strength = max(emissive)
        m["emissiveFactor"] = [c / strength for c in emissive]
        m["extensions"]["KHR_materials_emissive_strength"] = {"emissiveStrength": strength}
    return m


def build():
    blob = bytearray()
    g = {"asset": {"version": "2.0", "generator": "gjpt tools/make_cornell_box.py"},
         "extensionsUsed": ["KHR_materials_specular", "KHR_materials_emissive_strength"],
         "scene": 0, "scenes": [{"name": "cornell_box", "nodes": []}], "nodes": [], "meshes": [],
         "materials": [material("white", WHITE), material("red", RED), material("green", GREEN),
                       material("light", WHITE, LIGHT_RADIANCE)],
         "accessors": [], "bufferViews": [], "buffers": []}

    def add(values, fmt, ctype, atype, target, minmax=False):
        data = b"".join(struct.pack("<" + fmt, *v) if isinstance(v, tuple) else struct.pack("<" + fmt, v)
                        for v in values)
        g["bufferViews"].append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": target})
        blob.extend(data)
        acc = {"bufferView": len(g["bufferViews"]) - 1, "componentType": ctype, "count": len(values),
               "type": atype}
        if minmax:
            # min/max of the float32 values, as glTF validators require
            f32 = [struct.unpack("<3f", struct.pack("<3f", *v)) for v in values]
            acc["min"] = [min(v[i] for v in f32) for i in range(3)]
            acc["max"] = [max(v[i] for v in f32) for i in range(3)]
        g["accessors"].append(acc)
        return len(g["accessors"]) - 1

    for name, mat, (verts, idx) in shapes():
        attrs = {"POSITION": add([v[0] for v in verts], "3f", 5126, "VEC3", 34962, minmax=True),
                 "NORMAL": add([v[1] for v in verts], "3f", 5126, "VEC3", 34962),
                 "TEXCOORD_0": add([v[2] for v in verts], "2f", 5126, "VEC2", 34962)}
        ind = add(idx, "I", 5125, "SCALAR", 34963)
        g["meshes"].append({"name": name, "primitives": [
            {"attributes": attrs, "indices": ind, "material": mat, "mode": 4}]})
        g["nodes"].append({"name": name, "mesh": len(g["meshes"]) - 1})
    g["cameras"] = [{"name": "camera", "type": "perspective",
                     "perspective": {"yfov": math.radians(YFOV_DEG), "aspectRatio": 1.0,
                                     "znear": 0.001, "zfar": 100.0}}]
    g["nodes"].append({"name": "camera", "camera": 0, "translation": [0.0, 0.0, 3.9]})
    g["scenes"][0]["nodes"] = list(range(len(g["nodes"])))
    return g, bytes(blob)


def read_positions(path):
    """{mesh name: [float32 positions]} of a .gltf with an external buffer."""
    with open(path) as f:
        g = json.load(f)
    with open(os.path.join(os.path.dirname(path), g["buffers"][0]["uri"]), "rb") as f:
        b = f.read()
    out = {}
    for m in g["meshes"]:
        a = g["accessors"][m["primitives"][0]["attributes"]["POSITION"]]
        bv = g["bufferViews"][a["bufferView"]]
        off = bv.get("byteOffset", 0) + a.get("byteOffset", 0)
        out[m["name"]] = [struct.unpack_from("<3f", b, off + 12 * k) for k in range(a["count"])]
    return out


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(root, "scenes"))
    ap.add_argument("--check", metavar="REFERENCE.gltf")
    args = ap.parse_args()
    g, blob = build()
    g["buffers"] = [{"uri": "cornell_box.bin", "byteLength": len(blob)}]
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "cornell_box.bin"), "wb") as f:
        f.write(blob)
    with open(os.path.join(args.out, "cornell_box.gltf"), "w") as f:
        json.dump(g, f, indent=1)
        f.write("\n")
    tris = sum(g["accessors"][m["primitives"][0]["indices"]]["count"] // 3 for m in g["meshes"])
    print("wrote %s/cornell_box.gltf (+ .bin, %d bytes): %d meshes, %d triangles"
          % (args.out, len(blob), len(g["meshes"]), tris))
    if args.check:
        ours = read_positions(os.path.join(args.out, "cornell_box.gltf"))
        ref = read_positions(args.check)
        worst = 0.0
        for name, pts in ref.items():
            if name not in ours or len(ours[name]) != len(pts):
                print("check: mesh %s differs in vertex count" % name)
                return 1
            for p, q in zip(pts, ours[name]):
                worst = max(worst, max(abs(p[i] - q[i]) for i in range(3)))
        print("check: largest vertex difference from %s: %.3g" % (args.check, worst))
        return 0 if worst < 1e-5 else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
