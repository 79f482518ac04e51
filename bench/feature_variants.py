#!/usr/bin/env python3
"""The "without" scenes of bench/bench_features.sh: copies of demo scenes with one optics feature
turned off (GJPT_materials_medium's "double_refraction" false: the crystal entered at its mean
index; its "scattering" removed). Written into OUT with the scenes' .bin files beside them.

    python3 bench/feature_variants.py OUT
"""
import json
import os
import shutil
import sys

SCENES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes")


def variant(name, suffix, edit, out):
    with open(os.path.join(SCENES, name + ".gltf")) as f:
        gltf = json.load(f)
    changed = 0
    for mat in gltf.get("materials", []):
        medium = mat.get("extensions", {}).get("GJPT_materials_medium")
        if medium is not None:
            changed += edit(medium)
    if not changed:
        sys.exit(f"feature_variants: {name}.gltf has no medium that the '{suffix}' edit changes")
    for buf in gltf.get("buffers", []):   # the .bin beside the copy
        uri = buf.get("uri", "")
        if uri and not uri.startswith("data:"):
            shutil.copyfile(os.path.join(SCENES, uri), os.path.join(out, uri))
    with open(os.path.join(out, f"{name}_{suffix}.gltf"), "w") as f:
        json.dump(gltf, f, indent=1)


def no_double_refraction(medium):
    if medium.get("double_refraction"):
        medium["double_refraction"] = False
        return 1
    return 0


def no_scattering(medium):
    return 1 if medium.pop("scattering", None) is not None else 0


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "out/bench/features"
    os.makedirs(out, exist_ok=True)
    variant("calcite_rhomb", "mean_index", no_double_refraction, out)
    variant("aragonite_block", "mean_index", no_double_refraction, out)
    variant("rayleigh_beam", "no_scattering", no_scattering, out)
    variant("rayleigh_sky", "no_scattering", no_scattering, out)


if __name__ == "__main__":
    main()
