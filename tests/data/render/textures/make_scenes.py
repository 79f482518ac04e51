#!/usr/bin/env python3
"""Writes the small glTF scenes of tests/test_cl_textures.c (run from anywhere:
`python3 tests/data/render/textures/make_scenes.py`; the output goes next to this
script). Each scene is one self-contained .gltf file: buffer and PNG images as
base64 data URIs. Standard library only.

  mr.gltf         a quad (z = 0, 2 x 2) in front of the camera whose
                  metallicRoughnessTexture (2x1, nearest, TEXCOORD_1 = mirrored u,
                  undone by a KHR_texture_transform scale (-1, 1) offset (1, 0)) makes
                  its left half metallic and smooth (B = 255, G = 0) and its right
                  half a rough dielectric (B = 0, G = 255); factors metallic 1,
                  roughness 1. A large emitter behind the camera faces the quad.
  emissive.gltf   an emissive quad seen head-on, emissiveTexture 2x1 (nearest, sRGB)
                  left (255, 64, 0), right (0, 128, 255), emissiveFactor 1 and
                  KHR_materials_emissive_strength 2; black base.
  nee.gltf        a white Lambertian floor (y = 0) seen from above, lit only by a
                  small downward emitter off to the side (outside the view) with a
                  2x1 emissiveTexture: left (x < 0) 255, right 30 (grey), factor
                  (1, 0.8, 0.6) * strength 4.
  nee_split.gltf  the same floor and the emitter as two untextured quads, each half
                  with factor * the sRGB-decoded texel of nee.gltf.
"""
import base64
import json
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def png(pixels, w, h):
    """RGBA8 PNG of rows top to bottom."""
    raw = b"".join(b"\x00" + bytes(sum((list(p) for p in pixels[r * w:(r + 1) * w]), [])) for r in range(h))

    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def srgb_to_linear(c):
    c /= 255.0
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


class Gltf:
    def __init__(self):
        self.bin = bytearray()
        self.g = {"asset": {"version": "2.0", "generator": "gjpt tests/data/render/textures/make_scenes.py"},
                  "scenes": [{"nodes": []}], "scene": 0, "nodes": [], "meshes": [], "materials": [],
                  "accessors": [], "bufferViews": [], "extensionsUsed": []}

    def use(self, ext):
        if ext not in self.g["extensionsUsed"]:
            self.g["extensionsUsed"].append(ext)

    def accessor(self, values, ncomp, ctype, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        off = len(self.bin)
        fmt = "<" + ("f" if ctype == 5126 else "I") * len(values)
        self.bin += struct.pack(fmt, *values)
        self.g["bufferViews"].append({"buffer": 0, "byteOffset": off, "byteLength": len(values) * 4,
                                      "target": target})
        a = {"bufferView": len(self.g["bufferViews"]) - 1, "componentType": ctype,
             "count": len(values) // ncomp, "type": {1: "SCALAR", 2: "VEC2", 3: "VEC3"}[ncomp]}
        if ncomp == 3:
            a["min"] = [min(values[k::3]) for k in range(3)]
            a["max"] = [max(values[k::3]) for k in range(3)]
        self.g["accessors"].append(a)
        return len(self.g["accessors"]) - 1

    def quad(self, corners, normal, material, uv1=False):
        """corners: 4 points in the order (u, v) = (0, 1), (1, 1), (1, 0), (0, 0)
        (glTF v grows downward); two triangles wound counter-clockwise seen from
        `normal`."""
        pos = [c for p in corners for c in p]
        nrm = list(normal) * 4
        uv = [0, 1, 1, 1, 1, 0, 0, 0]
        attrs = {"POSITION": self.accessor(pos, 3, 5126, 34962), "NORMAL": self.accessor(nrm, 3, 5126, 34962),
                 "TEXCOORD_0": self.accessor(uv, 2, 5126, 34962)}
        if uv1:   # u mirrored
            attrs["TEXCOORD_1"] = self.accessor([1 - uv[k] if k % 2 == 0 else uv[k] for k in range(8)], 2, 5126,
                                                34962)
        idx = self.accessor([0, 1, 2, 0, 2, 3], 1, 5125, 34963)
        self.g["meshes"].append({"primitives": [{"attributes": attrs, "indices": idx, "material": material}]})
        self.g["nodes"].append({"mesh": len(self.g["meshes"]) - 1})
        self.g["scenes"][0]["nodes"].append(len(self.g["nodes"]) - 1)

    def material(self, m):
        self.g["materials"].append(m)
        return len(self.g["materials"]) - 1

    def texture(self, texels):
        """A 2x1 RGBA texture (left, right), nearest, clamp."""
        g = self.g
        g.setdefault("samplers", [{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}])
        g.setdefault("images", []).append(
            {"uri": "data:image/png;base64," + base64.b64encode(png(texels, 2, 1)).decode()})
        g.setdefault("textures", []).append({"sampler": 0, "source": len(g["images"]) - 1})
        return len(g["textures"]) - 1

    def camera(self, translation, rotation, yfov):
        self.g["cameras"] = [{"type": "perspective", "perspective": {"yfov": yfov, "aspectRatio": 1.0,
                                                                      "znear": 0.01}}]
        node = {"camera": 0, "translation": translation}
        if rotation:
            node["rotation"] = rotation
        self.g["nodes"].append(node)
        self.g["scenes"][0]["nodes"].append(len(self.g["nodes"]) - 1)

    def write(self, name):
        self.g["buffers"] = [{"byteLength": len(self.bin),
                              "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.bin)).decode()}]
        if not self.g["extensionsUsed"]:
            del self.g["extensionsUsed"]
        with open(os.path.join(HERE, name), "w") as f:
            json.dump(self.g, f, indent=1)
            f.write("\n")


def black_emitter(g, rgb, strength=None, tex=None):
    m = {"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0, "roughnessFactor": 1},
         "emissiveFactor": list(rgb)}
    ext = {}
    if strength is not None:
        g.use("KHR_materials_emissive_strength")
        ext["KHR_materials_emissive_strength"] = {"emissiveStrength": strength}
    g.use("KHR_materials_specular")
    ext["KHR_materials_specular"] = {"specularFactor": 0}
    m["extensions"] = ext
    if tex is not None:
        m["emissiveTexture"] = {"index": tex}
    return g.material(m)


def mr_scene():
    g = Gltf()
    tex = g.texture([(0, 0, 255, 255), (0, 255, 0, 255)])
    g.use("KHR_texture_transform")
    target = g.material({"name": "target", "pbrMetallicRoughness": {
        "baseColorFactor": [0.8, 0.6, 0.4, 1], "metallicFactor": 1, "roughnessFactor": 1,
        "metallicRoughnessTexture": {"index": tex, "texCoord": 1, "extensions": {
            "KHR_texture_transform": {"offset": [1, 0], "scale": [-1, 1], "texCoord": 1}}}}})
    g.quad([(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)], (0, 0, 1), target, uv1=True)
    light = black_emitter(g, (1, 1, 1), 3)
    # facing -z (toward the quad): wound counter-clockwise seen from -z
    g.quad([(3, -3, 4), (-3, -3, 4), (-3, 3, 4), (3, 3, 4)], (0, 0, -1), light)
    g.camera([0, 0, 3], None, 0.6)
    g.write("mr.gltf")


def emissive_scene():
    g = Gltf()
    tex = g.texture([(255, 64, 0, 255), (0, 128, 255, 255)])
    m = black_emitter(g, (1, 1, 1), 2, tex)
    g.quad([(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)], (0, 0, 1), m)
    g.camera([0, 0, 3], None, 0.6)
    g.write("emissive.gltf")


NEE_FACTOR = (1.0, 0.8, 0.6)
NEE_STRENGTH = 4.0
NEE_TEXELS = (255, 30)
EMITTER_Y, EMITTER_Z = 1.0, (-2.0, -1.5)


def floor(g):
    white = g.material({"name": "floor", "pbrMetallicRoughness": {
        "baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0, "roughnessFactor": 1},
        "extensions": {"KHR_materials_specular": {"specularFactor": 0}}})
    g.use("KHR_materials_specular")
    g.quad([(-3, 0, 3), (3, 0, 3), (3, 0, -3), (-3, 0, -3)], (0, 1, 0), white)
    # looking straight down: rotation -90 degrees about x
    g.camera([0, 3, 0], [-0.7071067811865476, 0, 0, 0.7071067811865476], 0.6)


def emitter_quad(g, x0, x1, m):
    """Facing -y: (u, v) = (0, 1) at (x0, z0), u along +x."""
    z0, z1 = EMITTER_Z
    g.quad([(x0, EMITTER_Y, z0), (x1, EMITTER_Y, z0), (x1, EMITTER_Y, z1), (x0, EMITTER_Y, z1)], (0, -1, 0), m)


def nee_scenes():
    g = Gltf()
    floor(g)
    tex = g.texture([(v, v, v, 255) for v in NEE_TEXELS])
    emitter_quad(g, -0.5, 0.5, black_emitter(g, NEE_FACTOR, NEE_STRENGTH, tex))
    g.write("nee.gltf")
    g = Gltf()
    floor(g)
    for k, (x0, x1) in enumerate(((-0.5, 0.0), (0.0, 0.5))):
        t = srgb_to_linear(NEE_TEXELS[k])
        emitter_quad(g, x0, x1, black_emitter(g, [c * t for c in NEE_FACTOR], NEE_STRENGTH))
    g.write("nee_split.gltf")


if __name__ == "__main__":
    mr_scene()
    emissive_scene()
    nee_scenes()
