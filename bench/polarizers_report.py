#!/usr/bin/env python3
"""Centre / bare-backlight ratios of the polarizer benchmark scenes (shared/bench/SCENES.md,
"Scene B"), ours and the peer's, from their EXRs, next to the expected values.

  python3 bench/polarizers_report.py OUT_DIR CONFIG...

Reads OUT_DIR/ours_<config>.exr and OUT_DIR/peer_<config>.exr (R, G, B). Regions (128x128,
camera at z = 5, yfov 30 deg): centre = the 21x21 pixels around the image centre (inside the
overlap of all sheets), bare = rows 5..30 (the backlight above the sheets)."""
import sys

import numpy as np
import OpenEXR

EXPECTED = {"d000": 0.5, "d030": 0.375, "d045": 0.25, "d060": 0.125, "d090": 0.0,
            "three_0_45_90": 0.125, "crossed_hwp45": 0.5, "crossed_qwp45": 0.25}


def luminance(path):
    f = OpenEXR.File(path)
    ch = f.channels()
    if "RGB" in ch:
        rgb = np.asarray(ch["RGB"].pixels, dtype=np.float64)
    else:
        rgb = np.stack([np.asarray(ch[c].pixels, dtype=np.float64) for c in "RGB"], axis=-1)
    return rgb @ np.array([0.2126, 0.7152, 0.0722])


def ratio(path):
    y = luminance(path)
    h, w = y.shape
    cy, cx = h // 2, w // 2
    centre = y[cy - 10:cy + 11, cx - 10:cx + 11].mean()
    bare = y[5:31, 5:w - 5].mean()
    return centre / bare


def main():
    out, configs = sys.argv[1], sys.argv[2:]
    print("| config | expected | ours | peer | ours - expected |")
    print("|---|---|---|---|---|")
    worst = 0.0
    for c in configs:
        o = ratio(f"{out}/ours_{c}.exr")
        p = ratio(f"{out}/peer_{c}.exr")
        worst = max(worst, abs(o - EXPECTED[c]))
        print(f"| {c} | {EXPECTED[c]:.4f} | {o:.4f} | {p:.4f} | {o - EXPECTED[c]:+.4f} |")
    print(f"worst |ours - expected| = {worst:.4f} (of the bare backlight)")


if __name__ == "__main__":
    main()
