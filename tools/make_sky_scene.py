#!/usr/bin/env python3
"""Writes scenes/sky_spheres.gltf, the demo scene of --sky (docs/sky.md).

A 400 x 400 m grey Lambertian ground (to the horizon, nearly), a black glossy dielectric sphere (glTF's coated diffuse,
ior 1.5, roughness 0.05: its reflection of the sky is polarized by Fresnel on top of the sky's
own polarization) and a clear glass sphere (KHR_materials_transmission), camera at eye height
looking toward the horizon (azimuth 0, -z) so that the upper half of the picture is sky;
camera 1 looks straight up at the zenith (120 degree field, image up toward -z): the sky alone. No light of its own:
render it with --sky (without, it gets the default white environment). Standard-library Python;
the builder is tools/make_optics_scenes.py's.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_optics_scenes as mos  # noqa: E402


def sky_spheres():
    s = mos.Scene("sky_spheres", "A black glossy and a clear glass sphere on a grey ground, made to be rendered "
                  "under the analytic polarized sky (render --sky ELEVATION,AZIMUTH[,TURBIDITY]; docs/sky.md).")
    ground = s.material("grey_ground", base=(0.3, 0.3, 0.3),
                        ext={"KHR_materials_specular": {"specularFactor": 0.0}})
    s.add("ground", mos.quad([0, 0, 0], [400, 0, 0], [0, 0, -400]), ground)
    black = s.material("black_glossy", base=(0.02, 0.02, 0.02), roughness=0.05)
    s.add("glossy_sphere", mos.sphere([-0.6, 0.5, 0], 0.5, 64, 32), black)
    glass = s.material("glass", base=(1.0, 1.0, 1.0), roughness=0.0,
                       ext={"KHR_materials_transmission": {"transmissionFactor": 1.0},
                            "KHR_materials_ior": {"ior": 1.5}})
    s.add("glass_sphere", mos.sphere([0.6, 0.5, 0], 0.5, 64, 32), glass)
    s.camera([0, 0.9, 3.2], [0, 0.9, 0], 60, aspect=1.5)
    # camera 1: straight up at the zenith, image up toward -z (azimuth 0), the sky dome alone
    s.camera([0, 0.9, 3.2], [0, 10.9, 3.2], 120, aspect=1.0, up=(0.0, 0.0, -1.0))
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(mos.ROOT, "scenes"))
    a = ap.parse_args()
    s = sky_spheres()
    s.write(a.out)
    print("%-28s %5d bytes of binary, %d materials" % (s.name, len(s.blob), len(s.g["materials"])))


if __name__ == "__main__":
    main()
