#!/usr/bin/env python3
"""Russian roulette policies: noise per sample against work per sample, no timing.

For each scene and policy, renders ours with seeds 1..2P (P seed pairs) and estimates from
each pair difference the per-sample noise variance as bench/noise_split.py does (RGB,
luminance Y, chroma), and from the render's profile (--profile-json) the work per sample:

  segments/sample  intersect work-items (camera + extension rays) per camera sample
  rays/sample      segments + shadow rays (next-event visibility tests) per camera sample

Efficiency = 1 / (variance x rays/sample) (higher is better; also by segments alone, the
shade work-items, most of the time on a CPU), for a renderer whose cost is
its rays: the time to a given RMSE is proportional to variance x time per sample. Printed
relative to the first policy. A policy is NAME=RENDER_ARGS[;CL_OPTIONS], e.g.
'T2=--rr-depth 2;-DGJ_RR_POLICY=1' (CL_OPTIONS go to GJPT_CL_OPTIONS).

  .venv/bin/python bench/rr_efficiency.py --scene NAME=S.gltf [--scene ...] \\
      --policy NAME=ARGS[;CLOPTS] [--policy ...] [--spp 128] [--res 128] [--pairs 2] [--out out/rr]

Images are cached in --out by (scene, policy, spp, res, seed); --fresh renders them again.
Writes OUT/rr_efficiency.json (every figure) and prints one table per scene."""
import argparse
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from noise_split import read_rgb, split  # noqa: E402


def render(a, scene, gltf, pol, args, clopts, seed):
    base = os.path.join(a.out, '%s_%s_%d_%d_s%d' % (scene, pol, a.res, a.spp, seed))
    exr, prof = base + '.exr', base + '.profile.json'
    if not a.fresh and os.path.exists(exr) and os.path.exists(prof):
        return exr, prof
    env = dict(os.environ)
    if clopts:
        env['GJPT_CL_OPTIONS'] = clopts
    else:
        env.pop('GJPT_CL_OPTIONS', None)
    cmd = [a.render, gltf, '-o', exr, '--spp', str(a.spp), '--seed', str(seed), '--exr-float', '--quiet',
           '--checkpoint', '0', '--width', str(a.res), '--height', str(a.res), '--profile-json', prof] + args
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        raise SystemExit('rr_efficiency: %s failed (%d):\n%s' % (' '.join(cmd), r.returncode, r.stderr[-2000:]))
    return exr, prof


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--scene', action='append', required=True, help='NAME=PATH.gltf')
    ap.add_argument('--policy', action='append', required=True, help='NAME=RENDER_ARGS[;CL_OPTIONS]')
    ap.add_argument('--spp', type=int, default=128)
    ap.add_argument('--res', type=int, default=128)
    ap.add_argument('--pairs', type=int, default=2)
    ap.add_argument('--out', default='out/rr')
    ap.add_argument('--render', default=os.path.join(HERE, '..', 'build', 'render'))
    ap.add_argument('--fresh', action='store_true')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    pols = []
    for p in a.policy:
        name, rest = p.split('=', 1)
        args, _, clopts = rest.partition(';')
        pols.append((name, args.split(), clopts.strip()))
    results = {}
    for sc in a.scene:
        scene, gltf = sc.split('=', 1)
        results[scene] = {}
        for name, args, clopts in pols:
            pairs, rays, segs = [], [], []
            for k in range(a.pairs):
                imgs = []
                for seed in (2 * k + 1, 2 * k + 2):
                    exr, prof = render(a, scene, gltf, name, args, clopts, seed)
                    imgs.append(read_rgb(exr))
                    r = json.load(open(prof))['rays']
                    segs.append(r['extension'] / r['camera'])
                    rays.append((r['extension'] + r['shadow']) / r['camera'])
                s = split(imgs[0], imgs[1], a.spp)
                pairs.append({k2: v for k2, v in s.items() if not k2.startswith('_')})
                pairs[-1]['mean_rgb'] = [float(v) for v in (0.5 * (imgs[0] + imgs[1])).reshape(-1, 3).mean(0)]
            results[scene][name] = {'args': ' '.join(args), 'cl_options': clopts, 'pairs': pairs,
                                    'segments_per_sample': float(np.mean(segs)), 'rays_per_sample': float(np.mean(rays))}
            print('%s %s done' % (scene, name), file=sys.stderr, flush=True)
    json.dump({'spp': a.spp, 'res': a.res, 'results': results}, open(os.path.join(a.out, 'rr_efficiency.json'), 'w'),
              indent=1)
    report(results)


def report(results):
    for scene, rs in results.items():
        names = list(rs)
        ref = rs[names[0]]
        print('\n%s: per-sample variance (pairs: %s), work per sample, efficiency 1/(var x rays) relative to %s'
              % (scene, ', '.join('seeds %d/%d' % (2 * k + 1, 2 * k + 2) for k in range(len(ref['pairs']))), names[0]))
        print('%-6s %10s %10s %10s %8s %8s   %-22s %-22s %-22s %s' % ('policy', 'var RGB', 'var Y', 'var chroma', 'segs/s',
                                                                      'rays/s', 'eff RGB (per pair)', 'eff Y', 'eff chroma',
                                                                      'eff RGB by segments'))
        for n in names:
            r = rs[n]
            line = '%-6s' % n
            for key in ('var_rgb', 'var_Y', 'var_chroma'):
                line += ' %10.4g' % np.mean([p[key] for p in r['pairs']])
            line += ' %8.3f %8.3f  ' % (r['segments_per_sample'], r['rays_per_sample'])
            for key in ('var_rgb', 'var_Y', 'var_chroma'):
                e = [(ref['rays_per_sample'] * pr[key]) / (r['rays_per_sample'] * p[key])
                     for p, pr in zip(r['pairs'], ref['pairs'])]
                line += ' %-22s' % ('%.3f (%s)' % (np.exp(np.mean(np.log(e))), ' '.join('%.2f' % x for x in e)))
            e = [(ref['segments_per_sample'] * pr['var_rgb']) / (r['segments_per_sample'] * p['var_rgb'])
                 for p, pr in zip(r['pairs'], ref['pairs'])]
            line += ' %.3f' % np.exp(np.mean(np.log(e)))
            print(line)


if __name__ == '__main__':
    main()
