#!/usr/bin/env python3
"""Rewrites a glTF file whose sheets carry polarizer / retarder parameters in material `extras`
(the benchmark scenes, shared/bench/SCENES.md "Scene B") with the GJPT_materials_optical_element
extension instead (docs/extensions/GJPT_materials_optical_element.md).

    python3 tools/convert_polarizer_extras.py in.gltf out.gltf [--keep-extras] [--required]

* {"polarizer": {"type": "ideal_linear_polarizer", "transmission_axis_world": a, "transmittance": t}}
  -> {"type": "linear_polarizer", "space": "world", "transmission_axis": a, "transmittance": t}
* {"retarder": {"type": "ideal_linear_retarder", "fast_axis_world": f, "retardance_deg": d}}
  -> {"type": "retarder", "space": "world", "fast_axis": f, "retardance_deg": d}
* theta_deg without a world axis: the bench convention (sheet in the xy plane, u along +x):
  axis (cos theta, -sin theta, 0).
The polarizer/retarder entries are removed from the material extras (and from the meshes'
extras) unless --keep-extras; the extension is added to extensionsUsed (and to
extensionsRequired with --required). Buffers and images with relative URIs are copied next
to the output when it is written to another directory. Standard library only.
"""
import argparse
import json
import math
import os
import shutil
import sys

EXT = "GJPT_materials_optical_element"


def world_axis(p, key):
    if key in p:
        a = p[key]
        if not (isinstance(a, list) and len(a) == 3 and all(isinstance(c, (int, float)) for c in a)):
            raise ValueError("%s: expected 3 numbers" % key)
        return [float(c) for c in a]
    if "theta_deg" not in p:
        raise ValueError("neither %s nor theta_deg" % key)
    th = math.radians(float(p["theta_deg"]))
    return [math.cos(th), -math.sin(th), 0.0]


def convert_material(m, keep):
    ex = m.get("extras")
    if not isinstance(ex, dict) or not ("polarizer" in ex or "retarder" in ex):
        return False
    if "polarizer" in ex and "retarder" in ex:
        raise ValueError("both polarizer and retarder")
    if "polarizer" in ex:
        p = ex["polarizer"]
        if p.get("type", "ideal_linear_polarizer") != "ideal_linear_polarizer":
            raise ValueError("unknown polarizer type %r" % p.get("type"))
        e = {"type": "linear_polarizer", "space": "world",
             "transmission_axis": world_axis(p, "transmission_axis_world")}
        key = "polarizer"
    else:
        p = ex["retarder"]
        if p.get("type", "ideal_linear_retarder") != "ideal_linear_retarder":
            raise ValueError("unknown retarder type %r" % p.get("type"))
        if "retardance_deg" not in p:
            raise ValueError("retarder without retardance_deg")
        e = {"type": "retarder", "space": "world", "fast_axis": world_axis(p, "fast_axis_world"),
             "retardance_deg": float(p["retardance_deg"])}
        key = "retarder"
    if "transmittance" in p and float(p["transmittance"]) != 1.0:
        e["transmittance"] = float(p["transmittance"])
    m.setdefault("extensions", {})[EXT] = e
    if not keep:
        del ex[key]
        if not ex:
            del m["extras"]
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--keep-extras", action="store_true", help="leave the extras in place")
    ap.add_argument("--required", action="store_true", help="list the extension in extensionsRequired too")
    a = ap.parse_args()
    with open(a.input) as f:
        g = json.load(f)
    n = 0
    for i, m in enumerate(g.get("materials", [])):
        try:
            n += convert_material(m, a.keep_extras)
        except ValueError as e:
            sys.exit("%s: material %d '%s': extras: %s" % (a.input, i, m.get("name", ""), e))
    if not a.keep_extras:
        for mesh in g.get("meshes", []):
            ex = mesh.get("extras")
            if isinstance(ex, dict):
                for key in ("polarizer", "retarder"):
                    ex.pop(key, None)
                if not ex:
                    del mesh["extras"]
    if n:
        used = g.setdefault("extensionsUsed", [])
        if EXT not in used:
            used.append(EXT)
        if a.required:
            req = g.setdefault("extensionsRequired", [])
            if EXT not in req:
                req.append(EXT)
    g.setdefault("asset", {}).setdefault("extras", {})["converted_by"] = "gjpt tools/convert_polarizer_extras.py"
    src_dir = os.path.dirname(os.path.abspath(a.input))
    out_dir = os.path.dirname(os.path.abspath(a.output))
    os.makedirs(out_dir, exist_ok=True)
    if src_dir != out_dir:
        for item in g.get("buffers", []) + g.get("images", []):
            uri = item.get("uri", "")
            if uri and not uri.startswith("data:") and "://" not in uri and not os.path.isabs(uri):
                dst = os.path.join(out_dir, uri)
                os.makedirs(os.path.dirname(dst), exist_ok=True)
                shutil.copyfile(os.path.join(src_dir, uri), dst)
    with open(a.output, "w") as f:
        json.dump(g, f, indent=1)
        f.write("\n")
    print("%s: %d sheet material(s) converted -> %s" % (a.input, n, a.output))


if __name__ == "__main__":
    main()
