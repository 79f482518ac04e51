#!/usr/bin/env python3
"""Writes tests/data/gjm/axis_cases.json: uniaxial media with their optic axis off the
coordinate axes, in the reference case format (gjm-reference/1, shared/reference/README.md
section 2), for the GJM tests.

Why: the reference set's uniaxial family has its axes along x, y or z, where the traceless
part A = Delta (c c^T - I/3) is stored exactly traceless. With a tilted axis the entries of
A, rounded to float, leave tr A ~ u |A|; a closed form that takes the characteristic
polynomial of A as traceless then splits the double root by sqrt(u) |A| and misses the
tolerance at large l |A| (calcite over centimetres: l |A| ~ 1e4).

Each case: a random unit axis c, Delta = 2 n Delta_n in [0.02, 0.35] (quartz to calcite),
g = n_o^2 + Delta/3; half of them dichroic (Im g = |Im Delta| keeps the medium passive;
Im Delta such that the path attenuates by about e^-0.5); l |A|_2 in {30, 300, 3000, 12000, 25000}. Every input is rounded to
float32 (as in the reference set) and A is rebuilt from the rounded coefficients exactly,
per the reference's A_definition; X = exp(i l g) expm(i l A) by mpmath at 60 digits.

  python3 tools/gen_gjm_axis_cases.py [OUT.json]
"""
import json
import random
import struct
import sys

import mpmath as mp

NAMES = ["g", "gq_xy", "gu_xy", "gv_xy", "gq_z", "gu_xz", "gv_xz", "gu_yz", "gv_yz"]


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def a_of(c):
    """A from the coefficients (reference A_definition), in mpmath complex."""
    k = {n: mp.mpc(c[n][0], c[n][1]) for n in NAMES}
    i = mp.mpc(0, 1)
    return mp.matrix([
        [(k["gq_xy"] + mp.mpf(2) / 3 * k["gq_z"]) / 2, (k["gu_xy"] - i * k["gv_xy"]) / 2,
         (k["gu_xz"] - i * k["gv_xz"]) / 2],
        [(k["gu_xy"] + i * k["gv_xy"]) / 2, (-k["gq_xy"] + mp.mpf(2) / 3 * k["gq_z"]) / 2,
         (k["gu_yz"] - i * k["gv_yz"]) / 2],
        [(k["gu_xz"] + i * k["gv_xz"]) / 2, (k["gu_yz"] + i * k["gv_yz"]) / 2, -mp.mpf(4) / 3 * k["gq_z"] / 2],
    ])


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "tests/data/gjm/axis_cases.json"
    mp.mp.dps = 60
    rng = random.Random(20261213)
    cases = []
    for n in range(30):
        while True:
            c = [rng.gauss(0, 1) for _ in range(3)]
            norm = sum(x * x for x in c) ** 0.5
            c = [x / norm for x in c]
            if max(abs(x) for x in c) < 0.95:  # off the coordinate axes
                break
        delta = complex(rng.uniform(0.02, 0.35), 0)
        target = [30, 300, 3000, 12000, 25000][n % 5]
        if n % 2:  # dichroic: attenuation of the ordinary wave e^-0.5 over the path
            delta += 1j * 0.5 / (target / (2 / 3 * delta.real))
        no2 = rng.uniform(1.9, 2.9)
        g = complex(no2 + delta.real / 3, abs(delta.imag))
        a = [[delta * (c[i] * c[j] - (1 / 3 if i == j else 0)) for j in range(3)] for i in range(3)]
        gq_z = -1.5 * a[2][2]
        coef = {
            "g": g,
            "gq_xy": a[0][0] - a[1][1],
            "gu_xy": a[0][1] + a[1][0],
            "gv_xy": 1j * (a[0][1] - a[1][0]),
            "gq_z": gq_z,
            "gu_xz": a[0][2] + a[2][0],
            "gv_xz": 1j * (a[0][2] - a[2][0]),
            "gu_yz": a[1][2] + a[2][1],
            "gv_yz": 1j * (a[1][2] - a[2][1]),
        }
        coefs = {k: [f32(v.real), f32(v.imag)] for k, v in coef.items()}
        A = a_of(coefs)
        norm2 = max(abs(x) for x in mp.eig(A)[0])  # A normal up to rounding: |A|_2 = spectral radius
        l = f32(target / float(norm2))
        gm = mp.mpc(*coefs["g"])
        X = mp.expm(A * mp.mpc(0, l)) * mp.exp(mp.mpc(0, l) * gm)
        cases.append({
            "id": "axis-%02d" % n,
            "family": "uniaxial_tilted" + ("_dichroic" if n % 2 else ""),
            "note": "axis (%.3f, %.3f, %.3f), Delta %.4g%+.4gi, l|A|_2 ~ %g" % (c[0], c[1], c[2], delta.real,
                                                                             delta.imag, target),
            "l": l,
            "coefs": coefs,
            "X": [[[float(mp.re(X[i, j])), float(mp.im(X[i, j]))] for j in range(3)] for i in range(3)],
            "derived": {"l_norm_A": float(l * norm2),
                        "cond_scale": float(l * (abs(complex(*coefs["g"])) + norm2))},
        })
    doc = {
        "format": "gjm-reference/1",
        "what": "uniaxial media with tilted optic axes (tools/gen_gjm_axis_cases.py); X = exp(i*l*Gamma)",
        "reference_method": "mpmath.expm at 60 digits on i*l*A times exp(i*l*g), A rebuilt from the float32 inputs",
        "error_metric": "err = ||X - X_ref||_F / max(1, ||X_ref||_F)",
        "cases": cases,
    }
    with open(out, "w") as fp:
        json.dump(doc, fp, indent=1)
    print("%s: %d cases" % (out, len(cases)))


if __name__ == "__main__":
    main()
