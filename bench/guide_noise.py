#!/usr/bin/env python3
"""The guided wavelength pdf (--spectral-guide) against p0: per-sample noise, ours against ours.

Reads the images bench/rr_efficiency.py renders and caches (OUT/SCENE_POLICY_RES_SPP_sSEED.exr,
seeds 1..2P) for a baseline policy and the others, and prints per scene and policy the
per-sample variance of RGB, Y and chroma (bench/noise_split.py's split(), mean over the seed
pairs) and its ratio to the baseline's (per pair in brackets), the median over 16x16 blocks
of the block chroma variance ratio policy / baseline, and the image mean's z against the
baseline's (standard error from the pair differences).

  .venv/bin/python bench/guide_noise.py --out out/lg --spp 128 --pairs 2 --base off \\
      --scene cornell --scene glass_metal ... --policy on --policy ..."""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from noise_split import read_rgb, split  # noqa: E402


def load(a, scene, pol):
    imgs = [read_rgb(os.path.join(a.out, '%s_%s_%d_%d_s%d.exr' % (scene, pol, a.res, a.spp, s)))
            for s in range(1, 2 * a.pairs + 1)]
    return [(imgs[2 * i], imgs[2 * i + 1]) for i in range(a.pairs)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--out', default='out/lg')
    ap.add_argument('--spp', type=int, default=128)
    ap.add_argument('--res', type=int, default=128)
    ap.add_argument('--pairs', type=int, default=2)
    ap.add_argument('--base', default='off')
    ap.add_argument('--scene', action='append', required=True)
    ap.add_argument('--policy', action='append', required=True)
    a = ap.parse_args()
    for scene in a.scene:
        base = load(a, scene, a.base)
        bs = [split(x, y, a.spp) for x, y in base]
        print('\n%s (%d spp, %d pairs): per-sample variance RGB / Y / chroma, ratio to %s [per pair], '
              'chroma block median ratio, image mean z (R G B)' % (scene, a.spp, a.pairs, a.base))
        for pol in [a.base] + a.policy:
            pairs = load(a, scene, pol)
            ss = [split(x, y, a.spp) for x, y in pairs]
            line = '%-14s' % pol
            for key in ('var_rgb', 'var_Y', 'var_chroma'):
                v = np.mean([s[key] for s in ss])
                r = [s[key] / b[key] for s, b in zip(ss, bs)]
                line += ' %8.4g (x%.3f [%s])' % (v, v / np.mean([b[key] for b in bs]), ' '.join('%.3f' % x for x in r))
            med = np.median(np.concatenate([(s['_blocks_chroma'] / b['_blocks_chroma']).ravel() for s, b in zip(ss, bs)]))
            line += '  blk x%.3f' % med
            m = np.mean([0.5 * (x + y) for x, y in pairs], 0).reshape(-1, 3)
            mb = np.mean([0.5 * (x + y) for x, y in base], 0).reshape(-1, 3)
            # variance of an image's mean: per-pixel variance / n, from the pair differences
            n = m.shape[0]
            vm = np.mean([((x - y) ** 2).reshape(-1, 3).mean(0) / 2 for x, y in pairs], 0) / n / (2 * a.pairs)
            vb = np.mean([((x - y) ** 2).reshape(-1, 3).mean(0) / 2 for x, y in base], 0) / n / (2 * a.pairs)
            z = (m.mean(0) - mb.mean(0)) / np.sqrt(vm + vb) if pol != a.base else np.zeros(3)
            line += '  z %s' % ' '.join('%+.2f' % x for x in z)
            print(line)


if __name__ == '__main__':
    main()
