#!/usr/bin/env python3
"""Writes gjpt's scattering-media scenes into scenes/ (glTF 2.0, .gltf + .bin).

Standard-library Python:  python3 tools/make_scatter_scenes.py [--out DIR]
(the glTF builder and geometry of tools/make_optics_scenes.py). Metres, +y up.

  rayleigh_beam   a collimated beam through a tank of Rayleigh-scattering fluid seen at 90 degrees,
                  part of it through a crossed and a parallel polarizer
  rayleigh_sky    a slab of Rayleigh "air" under a small sun, the sky seen from below it
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_optics_scenes import MED, ROOT, Scene, box, polarizer_ext, quad  # noqa: E402

LIGHTS = "KHR_lights_punctual"


def lights(s, defs):
    s.g.setdefault("extensions", {})[LIGHTS] = {"lights": defs}
    s.exts.add(LIGHTS)


def rayleigh_beam():
    s = Scene("rayleigh_beam", "A 10 cm beam (directional light through a hole in a black wall) along +x through a 2 m tank of index-matched Rayleigh-scattering "
              "fluid (sigma_s 1/m at 550 nm, 1/lambda^4), seen at 90 degrees: the scattered light is blue and "
              "polarized along y; behind a crossed analyzer (axis x, middle third) the beam vanishes, behind a "
              "parallel one (axis y, right third) it is as bright as bare (left third).")
    fluid = s.material("rayleigh_fluid", base=(1, 1, 1), ext={
        MED: {"kind": "isotropic", "ior": 1.0,
              "scattering": {"per_m": 1.0, "wavelength_nm": 550, "exponent": 4, "phase": "rayleigh"}}})
    s.add("tank", box([0, 0, 0], [2.0, 0.6, 0.6]), fluid)
    crossed = s.material("analyzer_x", base=(1, 1, 1), doubleSided=True,
                         ext=polarizer_ext(transmission_axis=[1, 0, 0]))
    parallel = s.material("analyzer_y", base=(1, 1, 1), doubleSided=True,
                          ext=polarizer_ext(transmission_axis=[0, 1, 0]))
    s.add("analyzer_crossed", quad([0.0, 0, 1.2], [0.55, 0, 0], [0, 0.5, 0]), crossed)
    s.add("analyzer_parallel", quad([0.55, 0, 1.2], [0.55, 0, 0], [0, 0.5, 0]), parallel)
    back = s.material("black_backdrop", base=(0.01, 0.01, 0.01))
    s.add("backdrop", quad([0, 0, -1.5], [6, 0, 0], [0, 3, 0]), back)
    # the beam: a directional light along +x through a 10 cm square hole in a black wall at
    # x = -1.3 (the wall blocks the rest; a node pointing along +x: -90 degrees about y)
    wall = s.material("black_wall", base=(0.01, 0.01, 0.01), doubleSided=True)
    h, e = 0.05, 0.6
    for k, (c, u, v) in enumerate([([-1.3, (h + e) / 2, 0], [0, e - h, 0], [0, 0, 2 * e]),
                                   ([-1.3, -(h + e) / 2, 0], [0, e - h, 0], [0, 0, 2 * e]),
                                   ([-1.3, 0, (h + e) / 2], [0, 2 * h, 0], [0, 0, e - h]),
                                   ([-1.3, 0, -(h + e) / 2], [0, 2 * h, 0], [0, 0, e - h])]):
        s.add("aperture_%d" % k, quad(c, u, v), wall)
    lights(s, [{"type": "directional", "name": "beam", "color": [1, 1, 1], "intensity": 300.0}])
    s.node("beam", rotation=[0, -math.sqrt(0.5), 0, math.sqrt(0.5)], extensions={LIGHTS: {"light": 0}})
    s.camera([0, 0, 4.0], [0, 0, 0], 22, aspect=2.0)
    return s


def rayleigh_sky():
    s = Scene("rayleigh_sky", "A 2 km slab of Rayleigh 'air' (index 1, sigma_s 9.6e-5/m at 550 nm: vertical optical "
              "depth 0.19 at 550 nm, 1/lambda^4) over a dark ground (albedo 0.1) under a directional sun 30 degrees above the horizon (azimuth "
              "-z); the camera just under the slab looks up at the sky 90 degrees from the sun, where single "
              "scattering is fully polarized.")
    air = s.material("rayleigh_air", base=(1, 1, 1), ext={
        MED: {"kind": "isotropic", "ior": 1.0,
              "scattering": {"per_m": 9.6e-5, "wavelength_nm": 550, "exponent": 4, "phase": "rayleigh"}}})
    # 40 km wide, from 20 m to 2020 m up (the scene's ray offsets are ~1e-5 of its size: the
    # camera stays 10 m clear of the slab and the ground)
    s.add("atmosphere", box([0, 1020.0, 0], [40000.0, 2000.0, 40000.0]), air)
    ground = s.material("ground", base=(0.1, 0.1, 0.1))
    s.add("ground", quad([0, 0, 0], [40000.0, 0, 0], [0, 0, -40000.0]), ground)
    elev = math.radians(30.0)
    # the light travels along -(sun direction); the sun is at elevation 30 deg toward -z
    sun = [0.0, math.sin(elev), -math.cos(elev)]
    # a directional light points along its node's -Z: R_x(a) (0, 0, -1) = (0, sin a, -cos a) = -sun
    # for a = pi + elevation
    ang = math.pi + elev
    lights(s, [{"type": "directional", "name": "sun", "color": [1, 1, 1], "intensity": 1.0}])
    s.node("sun", rotation=[math.sin(ang / 2), 0, 0, math.cos(ang / 2)], extensions={LIGHTS: {"light": 0}})
    # 90 degrees from the sun, in the vertical plane through it: elevation 120 deg toward -z = 60 deg toward +z
    view = [0.0, math.sin(math.radians(60.0)), math.cos(math.radians(60.0))]
    eye = [0.0, 10.0, 0.0]
    s.camera(eye, [eye[i] + view[i] for i in range(3)], 10, aspect=1.0, up=(0.0, 0.0, -1.0))
    return s


SCENES = [rayleigh_beam, rayleigh_sky]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "scenes"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for make in SCENES:
        sc = make()
        sc.generator = "gjpt tools/make_scatter_scenes.py"
        sc.g["asset"]["generator"] = "gjpt tools/make_scatter_scenes.py"
        sc.write(a.out)
        print("%-16s %5d bytes of binary, %d materials" % (sc.name, len(sc.blob), len(sc.g["materials"])))


if __name__ == "__main__":
    main()
