#!/usr/bin/env python3
"""Writes the C file of the CIE tables (host/spectral/spectrum.h) from the CIE data in data/cie
(copies of the founders' shared/reference/cie). Run by make:

    python3 tools/gen_cie_tables.py data/cie > build/gen/spectral/cie_tables.c

Inputs (CSV, see shared/reference/README.md section 4):
  cie1931_2deg_cmf_1nm.csv          CIE 1931 2-degree xbar, ybar, zbar, 360..830 nm, 1 nm
  d65_spd_5nm.csv                   CIE D65, 300..780 nm, 5 nm (the CIE table)
  d65_daylight_basis_5nm_300_830.csv  D65 from the daylight basis; used for 785..830 nm
                                    only, rounded to the CIE table's 4 decimals
  xyz_to_linear_srgb.csv            XYZ -> linear Rec.709 matrices

It also chooses the weights of the wavelength-sampling mixture (see
choose_sampling_weights) and writes them as constants, so the C code does not
depend on this script at run time. Deterministic: same inputs, same output.
"""
import csv
import decimal
import math
import os
import sys

LMIN, LMAX = 360, 830
N = LMAX - LMIN + 1  # 471 nodes, 1 nm apart

# Fraction of the wavelength pdf that is uniform over [360, 830]: keeps p > 0
# everywhere (the CMF fits fall to ~1e-26 at 830 nm).
UNIFORM_FRACTION = 0.02


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def wss_lobe(l, mu, a, b):
    """Wyman, Sloan, Shirley 2013, piecewise Gaussian g(mu; a, b)."""
    t = (l - mu) * (a if l < mu else b)
    return math.exp(-0.5 * t * t)


def wss_fit(l):
    """WSS 2013 multi-lobe fits of the CIE 1931 CMFs (paper's code listing)."""
    x = (0.362 * wss_lobe(l, 442.0, 0.0624, 0.0374)
         + 1.056 * wss_lobe(l, 599.8, 0.0264, 0.0323)
         - 0.065 * wss_lobe(l, 501.1, 0.0490, 0.0382))
    y = (0.821 * wss_lobe(l, 568.8, 0.0213, 0.0247)
         + 0.286 * wss_lobe(l, 530.9, 0.0613, 0.0322))
    z = (1.217 * wss_lobe(l, 437.0, 0.0845, 0.0278)
         + 0.681 * wss_lobe(l, 459.0, 0.0385, 0.0725))
    return (x, y, z)


def c_float(text):
    """A CSV number as a C float literal (keeps the CSV digits)."""
    if not any(ch in text for ch in ".eE"):
        text += ".0"
    return text + "f"


def trapezoid(v):
    return sum(v) - 0.5 * (v[0] + v[-1])


def choose_sampling_weights(cmf, d65, xyz_to_rgb):
    """Weights w (sum 1) of p ~ (1-eps) sum_k w_k fit_k/int(fit_k) + eps/470.

    Chosen for what the renderer outputs: linear Rec.709 R, G, B of light whose
    spectrum is D65 (every emitter is an uplifted colour times D65). The integrand
    of channel c is D65(l) rbar_c(l), rbar_c = the row c of XYZ -> RGB applied to
    the TABULATED CMFs; rbar_R has a large negative lobe in the blue-green, so R
    is the hardest channel. Minimise the largest relative variance per sample
    max_c [ int(f_c^2 / p) / (int f_c)^2 - 1 ] over a 0.005 grid on the simplex
    (so no channel is much noisier than the others). Integrals: trapezoid rule on
    the 1 nm nodes; D65 linearly interpolated from its 5 nm table.
    """
    fits = [wss_fit(LMIN + i) for i in range(N)]
    fint = [trapezoid([f[k] for f in fits]) for k in range(3)]
    integrand = [[d65[i] * sum(xyz_to_rgb[c][k] * cmf[i][k] for k in range(3)) for c in range(3)]
                 for i in range(N)]
    fint_c = [trapezoid([f[c] for f in integrand]) for c in range(3)]
    best = None
    steps = 200
    for a in range(steps + 1):
        for b in range(steps + 1 - a):
            w = (a / steps, b / steps, (steps - a - b) / steps)
            p = [(1 - UNIFORM_FRACTION) * sum(w[k] * f[k] / fint[k] for k in range(3))
                 + UNIFORM_FRACTION / (LMAX - LMIN) for f in fits]
            z = trapezoid(p)
            p = [q / z for q in p]
            rv = [trapezoid([f[c] ** 2 / q for f, q in zip(integrand, p)]) / fint_c[c] ** 2 - 1
                  for c in range(3)]
            score = max(rv)
            if best is None or score < best[0]:
                best = (score, w, rv)
    return best


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "cie")
    _, rows = read_csv(os.path.join(src, "cie1931_2deg_cmf_1nm.csv"))
    assert len(rows) == N and int(rows[0][0]) == LMIN and int(rows[-1][0]) == LMAX
    cmf_txt = [r[1:4] for r in rows]
    cmf = [tuple(float(v) for v in r) for r in cmf_txt]

    _, rows = read_csv(os.path.join(src, "d65_spd_5nm.csv"))
    d65 = {int(r[0]): r[1] for r in rows}
    _, rows = read_csv(os.path.join(src, "d65_daylight_basis_5nm_300_830.csv"))
    for r in rows:
        l = int(r[0])
        if l > 780:
            # CIE publishes D65 to 4 decimals; the basis values carry a 5th. The
            # CIE table rounds those halves down (795: 61.8779, 805: 55.7054,
            # 825: 58.8765), as Mitsuba's copy of it shows.
            d65[l] = str(decimal.Decimal(r[1]).quantize(
                decimal.Decimal("0.0001"), rounding=decimal.ROUND_HALF_DOWN))
    d65_txt = [d65[l] for l in range(LMIN, LMAX + 1, 5)]
    assert len(d65_txt) == 95

    _, rows = read_csv(os.path.join(src, "xyz_to_linear_srgb.csv"))
    mats = {}
    for r in rows:
        mats.setdefault(r[0], [None] * 3)[int(r[1])] = r[2:5]
    m = mats["derived_from_primaries_d65"]
    minv = mats["inverse_rgb_to_xyz_derived"]

    d65_5nm = [float(v) for v in d65_txt]
    d65_1nm = [d65_5nm[min(i // 5, 93)] + (d65_5nm[min(i // 5, 93) + 1] - d65_5nm[min(i // 5, 93)])
               * (i - 5 * min(i // 5, 93)) / 5.0 for i in range(N)]
    score, w, rv = choose_sampling_weights(cmf, d65_1nm, [[float(v) for v in r] for r in m])

    out = []
    o = out.append
    o("/* Made by make (tools/gen_cie_tables.py) from data/cie (colour-science 0.4.7 datasets")
    o(" * of the CIE tables, copied from shared/reference/cie); do not edit. */")
    o('#include "spectral/spectrum.h"')
    o("")
    o("/* CIE 1931 2-degree colour matching functions, 360..830 nm every 1 nm. */")
    for k, name in enumerate(("xbar", "ybar", "zbar")):
        o("const float gj_cie1931_%s[GJ_CIE_COUNT] = {" % name)
        for i in range(0, N, 6):
            o("    " + " ".join(c_float(cmf_txt[j][k]) + "," for j in range(i, min(i + 6, N))))
        o("};")
    o("")
    o("/* CIE D65 relative SPD, 360..830 nm every 5 nm: the CIE table to 780 nm, the")
    o(" * daylight-basis values (4 decimals, as the CIE table) for 785..830 nm. */")
    o("const float gj_d65_5nm[GJ_D65_COUNT] = {")
    for i in range(0, 95, 8):
        o("    " + " ".join(c_float(d65_txt[j]) + "," for j in range(i, min(i + 8, 95))))
    o("};")
    o("")
    o("/* XYZ -> linear Rec.709 (D65 white, no chromatic adaptation), derived at full")
    o(" * precision from the Rec.709 primaries and white (0.3127, 0.3290). */")
    o("const double gj_xyz_to_linear_srgb[3][3] = {")
    for r in m:
        o("    {%s}," % ", ".join(r))
    o("};")
    o("const double gj_linear_srgb_to_xyz[3][3] = {")
    for r in minv:
        o("    {%s}," % ", ".join(r))
    o("};")
    o("")
    o("/* Wavelength sampling mixture (tools/gen_cie_tables.py, choose_sampling_weights):")
    o(" * weights of the normalised WSS fits of xbar, ybar, zbar, minimising the largest")
    o(" * relative variance of linear Rec.709 R, G, B for D65 light (per sample: %s). */"
      % ", ".join("%.4f" % v for v in rv))
    o("const double gj_wavelength_mix_weights[3] = {%.3f, %.3f, %.3f};" % w)
    o("const double gj_wavelength_uniform_fraction = %r;" % UNIFORM_FRACTION)
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
