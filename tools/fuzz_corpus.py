#!/usr/bin/env python3
"""Seed corpora and the glTF dictionary of the fuzz targets (make fuzz, tests/fuzz/).

    tools/fuzz_corpus.py OUT_DIR RENDER [SHARED_SCENES]

OUT_DIR/gltf/: every .gltf and .glb of scenes/, tests/data/ and SHARED_SCENES
(../shared/scenes-external) up to 256 KiB (the fuzzer's -max_len), each .gltf made self-contained: its external buffers and images
inlined as base64 data URIs, so that a seed loads on its own (the fuzz target writes one file).
OUT_DIR/gltf.dict: every JSON object key of those seeds and every extension name, in
libFuzzer's dictionary syntax. OUT_DIR/exr/: small EXR files written by RENDER (RGB, with the
Stokes layers, half and float), the environment-map target's seeds. OUT_DIR/gjm/: the
reference case file and slices of it."""
import base64, glob, json, os, subprocess, sys

out, render = sys.argv[1], sys.argv[2]
shared = sys.argv[3] if len(sys.argv) > 3 else ""
mime = {".png": "image/png", ".jpg": "image/jpeg", ".jpeg": "image/jpeg", ".bin": "application/octet-stream"}
for d in ("gltf", "exr", "gjm"):
    os.makedirs(os.path.join(out, d), exist_ok=True)

keys = set()
def collect(node):
    if isinstance(node, dict):
        for k, v in node.items():
            keys.add(k)
            collect(v)
    elif isinstance(node, list):
        for v in node:
            collect(v)

def inline(doc, folder):
    for kind in ("buffers", "images"):
        for item in doc.get(kind, []):
            uri = item.get("uri")
            if not uri or uri.startswith("data:"):
                continue
            path = os.path.join(folder, uri.replace("%20", " "))
            if not os.path.isfile(path):
                continue
            with open(path, "rb") as f:
                data = base64.b64encode(f.read()).decode()
            item["uri"] = "data:%s;base64,%s" % (mime.get(os.path.splitext(path)[1].lower(), "application/octet-stream"), data)

sources = glob.glob("scenes/*.gltf") + glob.glob("scenes/*.glb")
sources += glob.glob("tests/data/**/*.gltf", recursive=True) + glob.glob("tests/data/**/*.glb", recursive=True)
if shared and os.path.isdir(shared):
    sources += glob.glob(shared + "/**/*.gltf", recursive=True) + glob.glob(shared + "/**/*.glb", recursive=True)
n = 0
for src in sorted(sources):
    name = src.replace("/", "_").replace(" ", "_")
    if src.endswith(".glb"):
        with open(src, "rb") as f:
            data = f.read()
        if len(data) > 256 << 10:
            continue
        with open(os.path.join(out, "gltf", name), "wb") as f:
            f.write(data)
    else:
        try:
            with open(src) as f:
                doc = json.load(f)
        except (ValueError, UnicodeDecodeError):
            continue   # the test suite's deliberately broken files stay out of the seeds
        collect(doc)
        inline(doc, os.path.dirname(src))
        text = json.dumps(doc)
        if len(text) > 256 << 10:
            continue
        with open(os.path.join(out, "gltf", name), "w") as f:
            f.write(text)
    n += 1
for ext in ("KHR_materials_ior", "KHR_materials_specular", "KHR_materials_transmission", "KHR_materials_volume",
            "KHR_materials_iridescence", "KHR_materials_emissive_strength", "KHR_materials_clearcoat",
            "KHR_materials_sheen", "KHR_materials_anisotropy", "KHR_materials_dispersion", "KHR_texture_transform",
            "KHR_lights_punctual", "KHR_materials_unlit", "extensionsUsed", "extensionsRequired", "extras"):
    keys.add(ext)
for f in glob.glob("docs/extensions/*.schema.json"):
    keys.add(os.path.basename(f).split(".")[0])
with open(os.path.join(out, "gltf.dict"), "w") as f:
    for k in sorted(keys):
        if k and all(32 <= ord(c) < 127 and c not in '"\\' for c in k):
            f.write('"%s"\n' % k)
    for tok in ("{", "}", "[", "]", ":", ",", "true", "false", "null", "-1", "1e30", "0.5", "glTF", "data:application/octet-stream;base64,"):
        f.write('"%s"\n' % tok.replace('"', '\\"'))

exr = 0
for opts, name in (([], "rgb_half"), (["--stokes"], "stokes"), (["--exr-float"], "rgb_float")):
    path = os.path.join(out, "exr", name + ".exr")
    r = subprocess.run([render, "tests/data/render/cornell.gltf", "--width", "8", "--height", "4", "--spp", "1",
                        "--quiet", "-o", path] + opts, capture_output=True)
    exr += r.returncode == 0

with open("tests/data/gjm/cases.json") as f:
    cases = json.load(f)
all_cases = cases["cases"]
for i, part in enumerate((all_cases[:1], all_cases[:8], all_cases[100:104], all_cases[-2:])):
    cases["cases"] = part
    cases["n_cases"] = len(part)
    with open(os.path.join(out, "gjm", "cases%d.json" % i), "w") as f:
        json.dump(cases, f)
print("fuzz corpus: %d glTF seeds, %d dictionary entries, %d EXR seeds, 4 gjm seeds in %s" % (n, len(keys), exr, out))
