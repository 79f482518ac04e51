#!/usr/bin/env python3
"""Writes the small hand-made glTF files that tests/test_host_scene.c loads.

Standard library only. Run from anywhere:  python3 tests/data/scenes/synthetic/make_synthetic.py
The outputs are committed; rerun only when this script changes.

Good files exercise one feature each (strips/fans, index types, hierarchy, mirror
transforms, normalized and sparse accessors, texture transforms, extensions, lights,
multiple scenes); bad_*.gltf files each carry one defect the loader must report.
"""
import base64
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

FLOAT, UBYTE, USHORT, UINT, BYTE, SHORT = 5126, 5121, 5123, 5125, 5120, 5122
FMT = {FLOAT: "f", UBYTE: "B", USHORT: "H", UINT: "I", BYTE: "b", SHORT: "h"}
NCOMP = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


class Builder:
    """Collects one binary buffer, its buffer views and accessors, and the glTF JSON."""

    def __init__(self):
        self.blob = bytearray()
        self.g = {"asset": {"version": "2.0", "generator": "gjpt make_synthetic.py"},
                  "buffers": [], "bufferViews": [], "accessors": [], "meshes": [],
                  "nodes": [], "scenes": [{"nodes": []}], "scene": 0}

    def view(self, data):
        while len(self.blob) % 4:
            self.blob.append(0)
        self.g["bufferViews"].append({"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)})
        self.blob += data
        return len(self.g["bufferViews"]) - 1

    def accessor(self, values, ctype, atype, normalized=False, minmax=False):
        n = NCOMP[atype]
        flat = [c for v in values for c in (v if isinstance(v, (list, tuple)) else [v])]
        data = struct.pack("<%d%s" % (len(flat), FMT[ctype]), *flat)
        acc = {"bufferView": self.view(data), "componentType": ctype, "count": len(flat) // n, "type": atype}
        if normalized:
            acc["normalized"] = True
        if minmax and ctype == FLOAT and all(math.isfinite(c) for c in flat):
            acc["min"] = [min(flat[i::n]) for i in range(n)]
            acc["max"] = [max(flat[i::n]) for i in range(n)]
        self.g["accessors"].append(acc)
        return len(self.g["accessors"]) - 1

    def mesh(self, name, prims):
        self.g["meshes"].append({"name": name, "primitives": prims})
        return len(self.g["meshes"]) - 1

    def node(self, **kw):
        self.g["nodes"].append(kw)
        return len(self.g["nodes"]) - 1

    def write(self, name, external_bin=None, bin_bytes=None, declared_length=None):
        data = bytes(self.blob) if bin_bytes is None else bin_bytes
        buf = {"byteLength": declared_length if declared_length is not None else len(self.blob)}
        if external_bin:
            buf["uri"] = external_bin
            if bin_bytes is not False:
                with open(os.path.join(HERE, external_bin), "wb") as f:
                    f.write(data)
        else:
            buf["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
        self.g["buffers"] = [buf]
        with open(os.path.join(HERE, name), "w") as f:
            json.dump(self.g, f, indent=1)
            f.write("\n")


QUAD = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]


def triangle_builder(pos=((0, 0, 0), (1, 0, 0), (0, 1, 0)), normals=True):
    b = Builder()
    attrs = {"POSITION": b.accessor(list(pos), FLOAT, "VEC3", minmax=True)}
    if normals:
        attrs["NORMAL"] = b.accessor([(0, 0, 1)] * len(pos), FLOAT, "VEC3")
    b.mesh("tri", [{"attributes": attrs, "indices": b.accessor([0, 1, 2], UBYTE, "SCALAR")}])
    b.g["scenes"][0]["nodes"].append(b.node(name="tri", mesh=0))
    return b


def modes():
    """Strip (4 verts -> 2 tris, ushort indices), fan (5 verts -> 3 tris, uint indices),
    non-indexed list (6 verts -> 2 tris), ubyte-indexed list, and a POINTS primitive."""
    b = Builder()
    strip_pos = b.accessor([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)], FLOAT, "VEC3", minmax=True)
    fan_pos = b.accessor([(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1), (-1, 1, 1)], FLOAT, "VEC3", minmax=True)
    list_pos = b.accessor([(0, 0, 2), (1, 0, 2), (0, 1, 2), (1, 0, 2), (1, 1, 2), (0, 1, 2)], FLOAT, "VEC3",
                          minmax=True)
    prims = [
        {"attributes": {"POSITION": strip_pos}, "indices": b.accessor([0, 1, 2, 3], USHORT, "SCALAR"), "mode": 5},
        {"attributes": {"POSITION": fan_pos}, "indices": b.accessor([0, 1, 2, 3, 4], UINT, "SCALAR"), "mode": 6},
        {"attributes": {"POSITION": list_pos}, "mode": 4},
        {"attributes": {"POSITION": strip_pos}, "indices": b.accessor([0, 1, 2, 2, 1, 3], UBYTE, "SCALAR")},
        {"attributes": {"POSITION": strip_pos}, "mode": 0},
    ]
    b.mesh("modes", prims)
    b.g["scenes"][0]["nodes"].append(b.node(name="modes", mesh=0))
    b.write("modes.gltf")


def hierarchy():
    """Parent TRS -> child matrix -> grandchild with the mesh; a mirrored sibling
    (scale -1 in x); normalized ubyte/ushort texcoords; a sparse position accessor;
    a default-material primitive; two scenes with "scene": 1."""
    b = Builder()
    pos = b.accessor([(0, 0, 0), (1, 0, 0), (0, 1, 0)], FLOAT, "VEC3", minmax=True)
    nrm = b.accessor([(0, 0, 1)] * 3, FLOAT, "VEC3")
    uv0 = b.accessor([(0, 0), (255, 0), (0, 51)], UBYTE, "VEC2", normalized=True)
    uv1 = b.accessor([(0, 0), (65535, 0), (0, 13107)], USHORT, "VEC2", normalized=True)
    idx = b.accessor([0, 1, 2], UBYTE, "SCALAR")
    # Sparse: base positions of the triangle with vertex 2 replaced by (0, 2, 0).
    sp_idx = b.view(struct.pack("<H", 2))
    sp_val = b.view(struct.pack("<3f", 0, 2, 0))
    base = dict(b.g["accessors"][pos])
    base["sparse"] = {"count": 1, "indices": {"bufferView": sp_idx, "componentType": USHORT},
                      "values": {"bufferView": sp_val}}
    del base["min"], base["max"]
    base["min"], base["max"] = [0, 0, 0], [1, 2, 0]
    b.g["accessors"].append(base)
    sparse_pos = len(b.g["accessors"]) - 1
    # Sparse without bufferView: zeros with vertices 1 and 2 set; its NORMAL has a zero
    # vector at vertex 1 (replaced by the face normal).
    sp2_idx = b.view(struct.pack("<2B", 1, 2))
    sp2_val = b.view(struct.pack("<6f", 1, 0, 0, 0, 1, 0))
    b.g["accessors"].append({"componentType": FLOAT, "count": 3, "type": "VEC3", "min": [0, 0, 0],
                             "max": [1, 1, 0],
                             "sparse": {"count": 2, "indices": {"bufferView": sp2_idx, "componentType": UBYTE},
                                        "values": {"bufferView": sp2_val}}})
    zero_pos = len(b.g["accessors"]) - 1
    zero_nrm = b.accessor([(0, 0, 1), (0, 0, 0), (0, 0, 1)], FLOAT, "VEC3")
    b.g["materials"] = [{"name": "plain"}]
    b.mesh("tri", [{"attributes": {"POSITION": pos, "NORMAL": nrm, "TEXCOORD_0": uv0, "TEXCOORD_1": uv1},
                    "indices": idx, "material": 0}])
    b.mesh("sparse", [{"attributes": {"POSITION": sparse_pos, "NORMAL": nrm}, "indices": idx}])
    b.mesh("sparse-zero", [{"attributes": {"POSITION": zero_pos, "NORMAL": zero_nrm}, "indices": idx,
                            "material": 0}])
    s = math.sqrt(0.5)
    # grandchild world = T(1,2,3) * Rz(90) * S(2) * M(translate 0,0,5) * I
    grandchild = b.node(name="grandchild", mesh=0)
    child = b.node(name="child", matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1], children=[grandchild])
    parent = b.node(name="parent", translation=[1, 2, 3], rotation=[0, 0, s, s], scale=[2, 2, 2],
                    children=[child])
    mirror = b.node(name="mirror", mesh=0, scale=[-1, 1, 1], translation=[0, 0, -4])
    sparse = b.node(name="sparse", mesh=1, translation=[0, 0, -8])
    sparse_zero = b.node(name="sparse-zero", mesh=2, translation=[0, 0, -12])
    other = b.node(name="other-scene", mesh=0, translation=[100, 0, 0])
    b.g["scenes"] = [{"name": "unused", "nodes": [other]},
                     {"name": "used", "nodes": [parent, mirror, sparse, sparse_zero]}]
    b.g["scene"] = 1
    b.write("hierarchy.gltf")


def materials_lights():
    """Every material extension we read, KHR_texture_transform, a long extras
    (cut with a warning), an embedded data-URI PNG, and the three punctual lights."""
    b = triangle_builder()
    b.g["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = b.accessor(
        [(0, 0), (1, 0), (0, 1)], FLOAT, "VEC2")
    b.g["meshes"][0]["primitives"][0]["material"] = 0
    b.g["meshes"][0]["primitives"].append(dict(b.g["meshes"][0]["primitives"][0], material=1))
    b.g["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(png_2x1()).decode(), "name": "px"}]
    b.g["samplers"] = [{"magFilter": 9728, "wrapS": 33071, "wrapT": 33648}]
    b.g["textures"] = [{"source": 0, "sampler": 0, "name": "two-pixels"}]
    used = ["KHR_materials_emissive_strength", "KHR_materials_specular", "KHR_materials_ior",
            "KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_dispersion",
            "KHR_materials_iridescence", "KHR_texture_transform", "KHR_lights_punctual",
            "KHR_materials_clearcoat"]
    b.g["extensionsUsed"] = used
    b.g["extensionsRequired"] = ["KHR_texture_transform"]
    b.g["materials"] = [
        {"name": "all-extensions",
         "pbrMetallicRoughness": {"baseColorFactor": [0.25, 0.5, 0.75, 0.9], "metallicFactor": 0.125,
                                  "roughnessFactor": 0.375,
                                  "baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform": {
                                      "offset": [0.5, 0.25], "rotation": math.pi / 2, "scale": [2, 3],
                                      "texCoord": 1}}},
                                  "metallicRoughnessTexture": {"index": 0}},
         "emissiveFactor": [1, 0.5, 0.25], "emissiveTexture": {"index": 0},
         "normalTexture": {"index": 0, "scale": 0.5},
         "alphaMode": "MASK", "alphaCutoff": 0.3, "doubleSided": True,
         "extensions": {
             "KHR_materials_emissive_strength": {"emissiveStrength": 4},
             "KHR_materials_specular": {"specularFactor": 0.7, "specularColorFactor": [0.9, 0.8, 0.6]},
             "KHR_materials_ior": {"ior": 1.7},
             "KHR_materials_transmission": {"transmissionFactor": 0.6, "transmissionTexture": {"index": 0}},
             "KHR_materials_volume": {"thicknessFactor": 0.2, "attenuationDistance": 3.5,
                                      "attenuationColor": [0.5, 0.6, 0.7]},
             "KHR_materials_dispersion": {"dispersion": 0.05},
             "KHR_materials_iridescence": {"iridescenceFactor": 0.8, "iridescenceIor": 1.4,
                                           "iridescenceThicknessMinimum": 150,
                                           "iridescenceThicknessMaximum": 500},
             "KHR_materials_clearcoat": {"clearcoatFactor": 1.0}},
         "extras": {"note": "x" * 1500}},
        {"name": "blend", "alphaMode": "BLEND", "extras": {"polarizer": {"theta_deg": 45.0}}},
    ]
    b.g["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "point", "color": [1, 0.5, 0.25], "intensity": 100, "range": 10},
        {"type": "spot", "intensity": 50, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
        {"type": "directional", "intensity": 3, "color": [0.5, 0.5, 1]}]}}
    s = math.sqrt(0.5)
    b.g["nodes"] += [
        {"name": "point", "translation": [1, 2, 3], "extensions": {"KHR_lights_punctual": {"light": 0}}},
        # rotated +90 degrees about x: local -Z points to world +Y
        {"name": "spot", "translation": [0, -1, 0], "rotation": [s, 0, 0, s],
         "extensions": {"KHR_lights_punctual": {"light": 1}}},
        {"name": "sun", "extensions": {"KHR_lights_punctual": {"light": 2}}},
    ]
    b.g["scenes"][0]["nodes"] += [1, 2, 3]
    b.write("materials_lights.gltf")


def png_2x1():
    """A 2x1 RGBA PNG: (255,0,0,255) (0,128,255,64)."""
    import zlib
    raw = b"\x00" + bytes([255, 0, 0, 255, 0, 128, 255, 64])

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 1, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def bad_files():
    with open(os.path.join(HERE, "bad_malformed.gltf"), "w") as f:
        f.write('{"asset": {"version": "2.0"}, "nodes": [ {"mesh": 0 }\n')
    # Buffer file that does not exist.
    triangle_builder().write("bad_missing_buffer.gltf", external_bin="does_not_exist.bin", bin_bytes=False)
    # External buffer shorter than its byteLength.
    b = triangle_builder()
    b.write("bad_short_buffer.gltf", external_bin="bad_short_buffer.bin", bin_bytes=bytes(b.blob[:20]))
    # Buffer view reaching past the end of the (correctly sized) buffer.
    b = triangle_builder()
    b.g["bufferViews"][0]["byteLength"] = len(b.blob) + 64
    b.write("bad_view_range.gltf")
    # Accessor count larger than its buffer view.
    b = triangle_builder()
    b.g["accessors"][1]["count"] = 300
    b.write("bad_accessor_range.gltf")
    # Accessor index that does not exist.
    b = triangle_builder()
    b.g["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 42
    b.write("bad_accessor_index.gltf")
    # Vertex index 7 with 3 vertices.
    b = triangle_builder()
    b.g["accessors"].append({"bufferView": b.view(bytes([0, 1, 7])), "componentType": UBYTE, "count": 3,
                             "type": "SCALAR"})
    b.g["meshes"][0]["primitives"][0]["indices"] = len(b.g["accessors"]) - 1
    b.write("bad_index_range.gltf")
    # NaN / infinite vertex data.
    triangle_builder(pos=((0, 0, 0), (1, float("nan"), 0), (0, 1, 0))).write("bad_nan_position.gltf")
    b = triangle_builder()
    b.g["accessors"].append({"bufferView": b.view(struct.pack("<9f", 0, 0, 1, 0, 0, float("inf"), 0, 0, 1)),
                             "componentType": FLOAT, "count": 3, "type": "VEC3"})
    b.g["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = len(b.g["accessors"]) - 1
    b.write("bad_inf_normal.gltf")
    b = triangle_builder()
    b.g["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = b.accessor(
        [(0, 0), (float("nan"), 0), (0, 1)], FLOAT, "VEC2")
    b.write("bad_nan_texcoord.gltf")
    # Texture whose image file does not exist.
    b = triangle_builder()
    b.g["images"] = [{"uri": "no_such_texture.png"}]
    b.g["textures"] = [{"source": 0}]
    b.g["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    b.g["meshes"][0]["primitives"][0]["material"] = 0
    b.write("bad_missing_texture.gltf")
    # Unsupported required extension.
    b = triangle_builder()
    b.g["extensionsUsed"] = ["KHR_draco_mesh_compression"]
    b.g["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    b.write("bad_required_extension.gltf")
    # A node that is its own descendant.
    b = triangle_builder()
    b.g["nodes"][0]["children"] = [1]
    b.g["nodes"].append({"name": "loop", "children": [0]})
    b.write("bad_node_cycle.gltf")
    # An accessor without bufferView (zeros) of 1e8 elements: refused, not allocated.
    b = triangle_builder()
    b.g["accessors"].append({"componentType": FLOAT, "count": 100000000, "type": "VEC3"})
    b.g["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = len(b.g["accessors"]) - 1
    b.write("bad_huge_accessor.gltf")
    # A light index that is not a whole number.
    b = triangle_builder()
    b.g["extensionsUsed"] = ["KHR_lights_punctual"]
    b.g["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "point"}]}}
    b.g["nodes"].append({"extensions": {"KHR_lights_punctual": {"light": 1e30}}})
    b.g["scenes"][0]["nodes"].append(1)
    b.write("bad_light_index.gltf")
    # Material index out of range.
    b = triangle_builder()
    b.g["meshes"][0]["primitives"][0]["material"] = 5
    b.write("bad_material_index.gltf")


if __name__ == "__main__":
    modes()
    hierarchy()
    materials_lights()
    bad_files()
