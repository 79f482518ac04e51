#!/usr/bin/env python3
"""Writes the small glTF files that tests/test_host_scene_optics.c loads.

Standard library only:  python3 tests/data/scenes/optics/make_optics_tests.py
The outputs are committed; rerun when this script or an example in docs/extensions/ changes.

* good_*.gltf: each vendor extension (docs/extensions/GJPT_*.md) with known values;
* bad_*.gltf: one defect each; the C test checks the message;
* examples/GJPT_*.gltf: the "Example" JSON block of each docs/extensions/GJPT_*.md,
  wrapped into a file with one quad per material (so the documented examples load).
Every file is self-contained (the buffer is a data: URI).
"""
import base64
import json
import math
import os
import re
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", "..", ".."))

ELEM, MED, COND, EMIT = ("GJPT_materials_optical_element", "GJPT_materials_medium",
                         "GJPT_materials_conductor", "GJPT_emitter_polarization")


def quad_and_box():
    """Buffer with a unit quad in the local xy plane (normal +z, CCW) and a closed cube."""
    blob = bytearray()
    views, accs = [], []

    def add(fmt, values, atype, count, target_min=None):
        while len(blob) % 4:
            blob.append(0)
        data = struct.pack("<" + fmt * len(values), *values)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data)})
        blob.extend(data)
        a = {"bufferView": len(views) - 1, "componentType": 5126 if fmt == "f" else 5123,
             "count": count, "type": atype}
        if target_min:
            a["min"], a["max"] = target_min
        accs.append(a)
        return len(accs) - 1

    qp = [-0.5, -0.5, 0, 0.5, -0.5, 0, 0.5, 0.5, 0, -0.5, 0.5, 0]
    qn = [0, 0, 1] * 4
    quad = (add("f", qp, "VEC3", 4, ([-0.5, -0.5, 0], [0.5, 0.5, 0])), add("f", qn, "VEC3", 4),
            add("H", [0, 1, 2, 0, 2, 3], "SCALAR", 6))
    # cube: 8 corners, 12 outward CCW triangles, no normals (flat)
    cp = []
    for z in (-0.5, 0.5):
        for y in (-0.5, 0.5):
            for x in (-0.5, 0.5):
                cp += [x, y, z]
    # corner index = x + 2y + 4z
    tris = [0, 2, 1, 1, 2, 3,  4, 5, 6, 5, 7, 6,  0, 1, 4, 1, 5, 4,  2, 6, 3, 3, 6, 7,
            0, 4, 2, 2, 4, 6,  1, 3, 5, 3, 7, 5]
    box = (add("f", cp, "VEC3", 8, ([-0.5] * 3, [0.5] * 3)), None, add("H", tris, "SCALAR", 36))
    return blob, views, accs, quad, box


def gltf(materials, nodes=None, used=None, required=None, box_materials=()):
    """One mesh per material (a quad, or a cube for indices in box_materials); one node per
    mesh unless `nodes` (list of dicts with "mesh") is given."""
    blob, views, accs, quad, box = quad_and_box()
    meshes = []
    for i in range(len(materials)):
        if i in box_materials:
            prim = {"attributes": {"POSITION": box[0]}, "indices": box[2], "material": i}
        else:
            prim = {"attributes": {"POSITION": quad[0], "NORMAL": quad[1]}, "indices": quad[2], "material": i}
        meshes.append({"name": "m%d" % i, "primitives": [prim]})
    if nodes is None:
        nodes = [{"name": "n%d" % i, "mesh": i, "translation": [2.0 * i, 0, 0]} for i in range(len(materials))]
    exts = set()
    for m in materials:
        exts.update(m.get("extensions", {}).keys())
    g = {"asset": {"version": "2.0", "generator": "gjpt make_optics_tests.py"},
         "extensionsUsed": sorted(exts | set(used or [])),
         "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes,
         "meshes": meshes, "materials": materials,
         "buffers": [{"byteLength": len(blob),
                      "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}],
         "bufferViews": views, "accessors": accs}
    if required:
        g["extensionsRequired"] = sorted(required)
    if not g["extensionsUsed"]:
        del g["extensionsUsed"]
    return g


def mat(name, ext=None, **kw):
    m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0,
                                                 "roughnessFactor": 1.0}}
    if ext:
        m["extensions"] = ext
    m.update(kw)
    return m


def write(rel, g):
    path = os.path.join(HERE, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(g, f, indent=1)
        f.write("\n")


def rot(axis, deg):
    """Unit quaternion (x, y, z, w) of a rotation by deg about a coordinate axis."""
    h = math.radians(deg) / 2
    q = [0.0, 0.0, 0.0, math.cos(h)]
    q["xyz".index(axis)] = math.sin(h)
    return q


# alpha-quartz, Ghosh 1999 (Opt. Commun. 163, 95): n^2 = A + B L^2/(L^2 - C) + D L^2/(L^2 - E),
# written as a 3-term Sellmeier with C_1 = 0 (B_1 = A - 1).
QUARTZ_O = {"sellmeier": {"B": [0.28604141, 1.07044083, 1.10202242], "C": [0.0, 1.00585997e-2, 100.0]}}
QUARTZ_E = {"sellmeier": {"B": [0.28851804, 1.09509924, 1.15662475], "C": [0.0, 1.02101864e-2, 100.0]}}


def good_files():
    # Elements. Material 0 (local axis +X) is drawn by node 0 rotated +90 deg about Z (world
    # axis +Y) and by node 1 unrotated (world +X: a copy "pol@node1"). Material 2: circular
    # polarizer, default QWP: node 3 unrotated (normal +Z), node 4 rotated 180 about Y (normal -Z).
    mats = [
        mat("pol", {ELEM: {"type": "linear_polarizer", "transmission_axis": [2, 0, 0],
                           "extinction_ratio": 10000, "transmittance": 0.81}}, doubleSided=True),
        mat("qwp", {ELEM: {"type": "retarder", "space": "world", "fast_axis": [1, 1, 0],
                           "retardance_waves": 0.25, "design_wavelength_nm": 550}}, doubleSided=True),
        mat("circ", {ELEM: {"type": "circular_polarizer", "transmission_axis": [1, 0, 0]}}, doubleSided=True),
        mat("hwp", {ELEM: {"type": "retarder", "fast_axis": [0, 1, 0], "retardance_deg": 180}}),
        mat("circ_given", {ELEM: {"type": "circular_polarizer", "transmission_axis": [1, 0, 0],
                                  "fast_axis": [1, -1, 0], "space": "world", "extinction_ratio": 100,
                                  "design_wavelength_nm": 560, "note": "unknown member"}}),
    ]
    nodes = [
        {"name": "pol_rot", "mesh": 0, "rotation": rot("z", 90)},
        {"name": "pol_plain", "mesh": 0, "translation": [0, 0, 1]},
        {"name": "qwp", "mesh": 1, "translation": [0, 0, 2]},
        {"name": "circ_front", "mesh": 2, "translation": [0, 0, 3]},
        {"name": "circ_flipped", "mesh": 2, "translation": [2, 0, 3], "rotation": rot("y", 180)},
        {"name": "hwp_scaled", "mesh": 3, "scale": [3, 0.5, 1], "rotation": rot("z", 30)},
        {"name": "circ_given", "mesh": 4, "translation": [0, 0, 4]},
    ]
    write("good_element.gltf", gltf(mats, nodes))

    # Media (cubes). Node 1 rotated +90 deg about X: local +Z -> world -Y.
    mats = [
        mat("glass", {MED: {"kind": "isotropic", "ior": {"cauchy": [1.5046, 0.0042]},
                            "attenuation": {"per_m": 2.0, "wavelength_nm": 500}}}),
        mat("quartz", {MED: {"kind": "uniaxial", "n_o": QUARTZ_O, "n_e": QUARTZ_E, "optic_axis": [0, 0, 1],
                             "absorption": [1e-7, 3e-7]}}),
        mat("biax", {MED: {"kind": "biaxial", "indices": [1.52, 1.53, {"abbe": {"nd": 1.55, "vd": 40}}],
                           "axes": [[1, 0, 0], [1, 1, 0], [0, 0, 5]], "space": "world"}}),
        mat("sugar", {MED: {"kind": "isotropic", "ior": 1.36, "absorption": 1e-6,
                            "rotatory_power": {"deg_per_mm": 0.0332, "wavelength_nm": 589.3},
                            "circular_dichroism": {"delta_kappa": 1e-6}}}),
        mat("raw", {MED: {"kind": "raw", "coefficients": {"g": [1.5, 1e-6], "gq_xy": [0.01, 0], "gv_xy": [0.002, 0]}}}),
        mat("raw_world", {MED: {"kind": "raw", "space": "world",
                                "coefficients": {"g": [1.5, 0], "gq_xy": [0.01, 0]}}}),
    ]
    nodes = [{"name": "glass", "mesh": 0},
             {"name": "quartz_rot", "mesh": 1, "rotation": rot("x", 90)},
             {"name": "biax", "mesh": 2, "rotation": rot("z", 45)},
             {"name": "sugar", "mesh": 3},
             {"name": "raw_rot", "mesh": 4, "rotation": rot("z", 90)},
             {"name": "raw_world", "mesh": 5, "rotation": rot("z", 90)}]
    write("good_medium.gltf", gltf(mats, nodes, box_materials=range(6)))

    mats = [
        mat("gold", {COND: {"metal": "Au"}}, pbrMetallicRoughness={"metallicFactor": 1.0, "roughnessFactor": 0.0}),
        mat("copper", {COND: {"metal": "Copper"}}),
        mat("const", {COND: {"n": 0.2, "k": 3.5}}),
        mat("plain_metal", pbrMetallicRoughness={"baseColorFactor": [0.9, 0.6, 0.3, 1], "metallicFactor": 1.0}),
    ]
    write("good_conductor.gltf", gltf(mats))

    # Emitters; node 1 rotated +90 deg about Z: local reference axis +Y -> world -X.
    em = {"emissiveFactor": [1, 1, 1]}
    mats = [
        mat("lin", {EMIT: {"type": "linear", "degree": 0.5, "angle_deg": 30}}, **em),
        mat("circ_right", {EMIT: {"type": "circular", "handedness": "right", "reference_axis": [0, 1, 0]}}, **em),
        mat("ell_left", {EMIT: {"type": "elliptical", "handedness": "left", "ellipticity_deg": 20,
                                "angle_deg": -45, "space": "world", "reference_axis": [0, 0, 1]}}, **em),
        mat("unpol", {EMIT: {"type": "unpolarized", "handedness": "left", "extras": {"note": "fine"}}}, **em),
        mat("not_emissive", {EMIT: {"type": "linear"}}),
    ]
    nodes = [{"name": "lin", "mesh": 0}, {"name": "circ_rot", "mesh": 1, "rotation": rot("z", 90)},
             {"name": "ell", "mesh": 2}, {"name": "unpol", "mesh": 3}, {"name": "ne", "mesh": 4}]
    write("good_emitter.gltf", gltf(mats, nodes))

    vol = {"KHR_materials_transmission": {"transmissionFactor": 1.0},
           "KHR_materials_ior": {"ior": 1.6},
           "KHR_materials_volume": {"thicknessFactor": 0.1, "attenuationDistance": 0.5,
                                    "attenuationColor": [0.9, 0.5, 0.2]},
           "KHR_materials_dispersion": {"dispersion": 0.5}}
    thin = {"KHR_materials_transmission": {"transmissionFactor": 1.0},
            "KHR_materials_volume": {"thicknessFactor": 0.0}}
    over = dict(vol)
    over[MED] = {"kind": "isotropic", "ior": 1.33}
    write("good_khr_volume.gltf", gltf([mat("flint", vol), mat("thin", thin), mat("override", over)],
                                       box_materials=range(3)))

    # The same extensions listed as required: must load.
    mats = [mat("pol", {ELEM: {"type": "linear_polarizer", "transmission_axis": [1, 0, 0]}}),
            mat("au", {COND: {"metal": "gold"}}),
            mat("med", {MED: {"kind": "isotropic", "ior": 1.5}}),
            mat("em", {EMIT: {"type": "linear"}}, emissiveFactor=[1, 1, 1])]
    write("good_required.gltf", gltf(mats, required=[ELEM, MED, COND, EMIT], box_materials=(2,)))

    # a medium on an open surface (a quad): loads, with a warning
    write("good_medium_open.gltf", gltf([mat("film", {MED: {"kind": "isotropic", "ior": 1.5}})]))

    # Nesting priorities of media (GJPT_materials_medium.priority, or the material's extras
    # for a KHR_materials_volume medium) and the retarder's off-axis model.
    mats = [mat("glass_p2", {MED: {"kind": "isotropic", "ior": 1.5, "priority": 2}}),
            mat("khr_m1", vol, extras={"gjpt_medium_priority": -1}),
            mat("plain", {MED: {"kind": "isotropic", "ior": 1.33}}),
            mat("retarder_mitsuba", {ELEM: {"type": "retarder", "fast_axis": [1, 0, 0], "retardance_deg": 90,
                                            "off_axis": "mitsuba"}}),
            mat("retarder_none", {ELEM: {"type": "retarder", "fast_axis": [1, 0, 0], "retardance_deg": 90,
                                         "off_axis": "none"}}),
            mat("calcite_dr", {MED: {"kind": "uniaxial", "n_o": 1.6584, "n_e": 1.4864, "optic_axis": [1, 0, 1],
                                     "double_refraction": True}})]
    write("good_priority_off_axis.gltf", gltf(mats, box_materials=(0, 1, 2, 5)))

    # bench-style extras without the world axis (theta only): warning, bench convention
    ex = mat("p", extras={"polarizer": {"type": "ideal_linear_polarizer", "theta_deg": 30}})
    write("good_extras_theta.gltf", gltf([ex]))


def bad(name, ext_name, body, box=False, **kw):
    m = mat("bad_" + name, {ext_name: body} if ext_name else None, **kw)
    write("bad_%s.gltf" % name, gltf([mat("ok"), m], box_materials=(1,) if box else ()))


def bad_files():
    E = ELEM
    bad("element_type", E, {"type": "wire_grid", "transmission_axis": [1, 0, 0]})
    bad("element_axis_zero", E, {"type": "linear_polarizer", "transmission_axis": [0, 0, 0]})
    bad("element_axis_count", E, {"type": "linear_polarizer", "transmission_axis": [1, 0]})
    bad("element_axis_missing", E, {"type": "retarder", "retardance_deg": 90})
    bad("element_type_missing", E, {"transmission_axis": [1, 0, 0]})
    bad("element_extinction", E, {"type": "linear_polarizer", "transmission_axis": [1, 0, 0], "extinction_ratio": 0.5})
    bad("element_transmittance", E, {"type": "linear_polarizer", "transmission_axis": [1, 0, 0], "transmittance": 1.5})
    bad("element_waves_no_design", E, {"type": "retarder", "fast_axis": [1, 0, 0], "retardance_waves": 0.25})
    bad("element_two_retardances", E, {"type": "retarder", "fast_axis": [1, 0, 0], "retardance_waves": 0.25,
                                       "retardance_deg": 90, "design_wavelength_nm": 550})
    bad("element_space", E, {"type": "linear_polarizer", "transmission_axis": [1, 0, 0], "space": "object"})
    bad("element_axis_type", E, {"type": "linear_polarizer", "transmission_axis": "x"})
    bad("element_not_object", E, 5)
    bad("element_circular_closed", E, {"type": "circular_polarizer", "transmission_axis": [1, 0, 0]}, box=True)
    bad("element_circular_axis_normal", E, {"type": "circular_polarizer", "transmission_axis": [0, 0, 1]})
    M = MED
    bad("medium_kind", M, {"kind": "plasma", "ior": 1.5}, box=True)
    bad("medium_kind_missing", M, {"ior": 1.5}, box=True)
    bad("medium_optic_axis", M, {"kind": "uniaxial", "n_o": 1.54, "n_e": 1.55, "optic_axis": [0, 1]}, box=True)
    bad("medium_optic_axis_zero", M, {"kind": "uniaxial", "n_o": 1.54, "n_e": 1.55, "optic_axis": [0, 0, 0]}, box=True)
    bad("medium_ior_negative", M, {"kind": "isotropic", "ior": -1.5}, box=True)
    bad("medium_ior_zero", M, {"kind": "uniaxial", "n_o": 1.5, "n_e": 0, "optic_axis": [0, 0, 1]}, box=True)
    bad("medium_ior_string", M, {"kind": "isotropic", "ior": "glass"}, box=True)
    bad("medium_ior_model", M, {"kind": "isotropic", "ior": {"herzberger": [1, 2]}}, box=True)
    bad("medium_sellmeier_pole", M, {"kind": "isotropic",
                                     "ior": {"sellmeier": {"B": [1.0, 0, 0], "C": [0.25, 0, 0]}}}, box=True)
    bad("medium_sellmeier_short", M, {"kind": "isotropic", "ior": {"sellmeier": {"B": [1.0, 0], "C": [0.01, 0, 0]}}},
        box=True)
    bad("medium_abbe_vd", M, {"kind": "isotropic", "ior": {"abbe": {"nd": 1.5, "vd": 0}}}, box=True)
    bad("medium_axes_degenerate", M, {"kind": "biaxial", "indices": [1.5, 1.6, 1.7],
                                      "axes": [[1, 0, 0], [2, 0, 0], [0, 0, 1]]}, box=True)
    bad("medium_axes_zero", M, {"kind": "biaxial", "indices": [1.5, 1.6, 1.7],
                                "axes": [[1, 0, 0], [0, 0, 0], [0, 0, 1]]}, box=True)
    bad("medium_priority", M, {"kind": "isotropic", "ior": 1.5, "priority": 1.5}, box=True)
    bad("medium_double_refraction", M, {"kind": "uniaxial", "n_o": 1.66, "n_e": 1.49, "optic_axis": [0, 0, 1],
                                        "double_refraction": "yes"}, box=True)
    bad("extras_priority", None, None, box=True, extras={"gjpt_medium_priority": "high"},
        extensions={"KHR_materials_transmission": {"transmissionFactor": 1.0},
                    "KHR_materials_volume": {"thicknessFactor": 0.1}})
    bad("element_off_axis", E, {"type": "retarder", "fast_axis": [1, 0, 0], "retardance_deg": 90,
                                "off_axis": "cosine"})
    bad("medium_indices_count", M, {"kind": "biaxial", "indices": [1.5, 1.6],
                                    "axes": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}, box=True)
    bad("medium_absorption_negative", M, {"kind": "isotropic", "ior": 1.5, "absorption": -0.1}, box=True)
    bad("medium_attenuation_no_lambda", M, {"kind": "isotropic", "ior": 1.5, "attenuation": {"per_m": 1.0}}, box=True)
    bad("medium_raw_no_g", M, {"kind": "raw", "coefficients": {"gq_xy": [0.01, 0]}}, box=True)
    bad("medium_raw_complex", M, {"kind": "raw", "coefficients": {"g": [1.5, 0], "gq_xy": [0.01]}}, box=True)
    bad("medium_raw_gain", M, {"kind": "raw", "coefficients": {"g": [1.5, 0], "gv_xy": [0, 0.002]}}, box=True)
    bad("medium_cd_no_absorption", M, {"kind": "isotropic", "ior": 1.5,
                                       "circular_dichroism": {"delta_kappa": 1e-5}}, box=True)
    bad("medium_rotatory_missing", M, {"kind": "isotropic", "ior": 1.5,
                                       "rotatory_power": {"wavelength_nm": 589}}, box=True)
    bad("medium_with_element", M, {"kind": "isotropic", "ior": 1.5}, box=True,
        extras={"polarizer": {"transmission_axis_world": [1, 0, 0]}})
    C = COND
    bad("conductor_metal", C, {"metal": "unobtainium"})
    bad("conductor_both", C, {"metal": "Au", "n": 0.2, "k": 3})
    bad("conductor_k_negative", C, {"n": 0.2, "k": -3})
    bad("conductor_n_zero", C, {"n": 0, "k": 3})
    bad("conductor_metal_type", C, {"metal": 79})
    X = EMIT
    ee = {"emissiveFactor": [1, 1, 1]}
    bad("emitter_degree", X, {"type": "linear", "degree": 1.5}, **ee)
    bad("emitter_degree_negative", X, {"type": "linear", "degree": -0.1}, **ee)
    bad("emitter_type", X, {"type": "radial"}, **ee)
    bad("emitter_handedness_missing", X, {"type": "circular"}, **ee)
    bad("emitter_handedness", X, {"type": "circular", "handedness": "clockwise"}, **ee)
    bad("emitter_ellipticity", X, {"type": "elliptical", "handedness": "left", "ellipticity_deg": 60}, **ee)
    bad("emitter_reference_axis", X, {"type": "linear", "reference_axis": [0, 0, 0]}, **ee)
    bad("extras_axis", None, None, extras={"polarizer": {"transmission_axis_world": [1, 0]}})
    bad("extras_type", None, None, extras={"retarder": {"type": "wave_plate", "fast_axis_world": [1, 0, 0],
                                                        "retardance_deg": 90}})
    bad("extras_retardance_missing", None, None, extras={"retarder": {"fast_axis_world": [1, 0, 0]}})

    # Caught by the JSON Schemas (docs/extensions/*.schema.json, checked on load after the
    # loader's own checks) and not by those: a member the type or kind does not use (which the
    # loader ignores with a warning) given with a wrong type or range, or a member combination
    # the schema rules out for every type; "extensions" that is not an object.
    bad("schema_element_extensions", E, {"type": "linear_polarizer", "transmission_axis": [1, 0, 0], "extensions": 5})
    bad("schema_element_retardances", E, {"type": "linear_polarizer", "transmission_axis": [1, 0, 0],
                                          "retardance_deg": 90, "retardance_waves": 0.25, "design_wavelength_nm": 550})
    bad("schema_medium_unused_axis", M, {"kind": "isotropic", "ior": 1.5, "optic_axis": [0, 1]}, box=True)
    bad("schema_medium_raw_absorption", M, {"kind": "raw", "coefficients": {"g": [1.5, 0]}, "absorption": -0.1},
        box=True)
    bad("schema_emitter_handedness", X, {"type": "linear", "handedness": "up"}, **ee)


def examples():
    """Each docs/extensions/GJPT_*.md: the first ```json block after '## Example' is a
    list of materials; one quad each (a cube for media)."""
    docs = os.path.join(ROOT, "docs", "extensions")
    if not os.path.isdir(docs):
        return
    for fn in sorted(os.listdir(docs)):
        if not (fn.startswith("GJPT_") and fn.endswith(".md")):
            continue
        text = open(os.path.join(docs, fn)).read()
        m = re.search(r"## Example.*?```json\n(.*?)```", text, re.S)
        if not m:
            raise SystemExit("%s: no '## Example' json block" % fn)
        mats = json.loads(m.group(1))
        box = range(len(mats)) if "medium" in fn else ()
        write(os.path.join("examples", fn[:-3] + ".gltf"), gltf(mats, box_materials=box))


def check_schemas():
    """With the jsonschema package (optional; a second opinion on the loader's own validator,
    host/scene/json_schema.hpp): every GJPT extension object in the good files and examples
    validates against docs/extensions/*.schema.json; lists the bad files the schema alone also
    rejects (the others are caught only by the loader's semantic checks; test_bad_input's
    kSchemaPasses lists those)."""
    try:
        import jsonschema
    except ImportError:
        print("jsonschema not installed: schemas not checked")
        return
    docs = os.path.join(ROOT, "docs", "extensions")
    schemas = {}
    for name in (ELEM, MED, COND, EMIT):
        s = json.load(open(os.path.join(docs, name + ".schema.json")))
        jsonschema.Draft202012Validator.check_schema(s)
        schemas[name] = jsonschema.Draft202012Validator(s)
    files = []
    for d, _, fs in os.walk(HERE):
        files += [os.path.join(d, f) for f in fs if f.endswith(".gltf") and "bench" not in d]
    rejected = []
    for f in sorted(files):
        g = json.load(open(f))
        errs = []
        for m in g.get("materials", []):
            for name, body in m.get("extensions", {}).items():
                if name in schemas:
                    errs += [e.message for e in schemas[name].iter_errors(body)]
        rel = os.path.relpath(f, HERE)
        if os.path.basename(f).startswith("bad_"):
            if errs:
                rejected.append(os.path.basename(f)[4:-5])
        elif errs:
            raise SystemExit("%s: schema errors: %s" % (rel, errs))
    print("schemas: good files and examples valid; schema also rejects: " + " ".join(rejected))


if __name__ == "__main__":
    good_files()
    bad_files()
    examples()
    check_schemas()
