#!/usr/bin/env python3
"""Noise per sample, split into luminance and chroma, ours against the peer (Mitsuba 3).

Renders one scene twice (seeds 1 and 2) at the same spp with ours and with the peer, and
from each pair difference D = A - B (linear Rec.709 RGB, per pixel) estimates the noise
variance of ONE sample (Var[A - B] = 2 Var[A], Var[A] = Var[sample] / spp):

  var_rgb     spp * mean over pixels and channels of D_c^2 / 2
  var_Y       spp * mean of D_Y^2 / 2,   D_Y = 0.2126 D_R + 0.7152 D_G + 0.0722 D_B
  var_chroma  spp * mean over pixels and channels of (D_c - D_Y)^2 / 2
              (the colour left after the grey of the same luminance is taken away)

and the same with the 0.1% largest per-pixel values of |D|^2 dropped ("trimmed": how much
rare fireflies decide the figure), and the median over 16x16-pixel blocks of the ratio of the
block variances (a figure that the emitter's edge pixels, whose variance dominates the
image means, do not decide). Ratios ours/peer are per-sample noise ratios (samples
cost different time in the two renderers: this script measures no time unless --timing).
Also the RMSE (all channels) of seed 1 at spp and of the pair's mean against a reference
(the peer, REF_VARIANT at REF_SPP, seed 100, cached in --out) and the relative mean bias.

  .venv/bin/python bench/noise_split.py --gltf S.gltf --xml S.xml --name S [--spp 256]
      [--res 128] [--out out/chroma] [--label now] [--timing] [--target 0.05]
      [--ours-device NAME ...] [--variant V ...]

--ours-device (repeatable): our render on each named OpenCL device (render's --device: an
index or a substring of "platform / device", e.g. pthread for PoCL, Intel for Intel's CPU
runtime), one row and one set of ratios per device; default: render's default device.

--timing: also prints samples/s of ours (the render's --verbose figure, set-up excluded)
and of the peer (its timed second render call), and the time to --target RMSE as
t * (RMSE / target)^2 (RMSE ~ 1/sqrt(spp)). The peer's images are cached per (scene,
variant, spp, res, seed) unless --timing or --fresh-peer. Prints one table; writes
OUT/NAME_LABEL.json.

--timing-rounds K (with --timing): then K rounds of timing renders at --timing-spp (default
--spp), ours on each device and the peer in each variant one after the other (ours first in
even rounds, the peer first in odd ones), and the time to --target RMSE over the peer's taken
from each round's pair of render times: (t_ours / t_peer) (RMSE_ours / RMSE_peer)^2, the
RMSEs from the seed-1 images above. Printed as the median over the rounds with its range: a
machine whose speed swings between minutes (this VM: up to 1.6x) moves both renders of a
round alike, where the single pair of the main renders can catch ours in a slow minute and
the peer in a fast one."""
import argparse
import json
import os
import re
import subprocess
import sys

import numpy as np
import OpenEXR

HERE = os.path.dirname(os.path.abspath(__file__))
Y709 = np.array([0.2126, 0.7152, 0.0722])


def read_rgb(path):
    with OpenEXR.File(path, separate_channels=True) as f:
        c = f.channels()
        return np.stack([np.asarray(c[k].pixels, np.float64) for k in 'RGB'], -1)


def shared_dir():
    for d in (os.path.join(HERE, '..', '..', 'shared'), os.path.join(HERE, '..', 'shared'), '/work/shared'):
        if os.path.isdir(os.path.join(d, 'bench')):
            return os.path.abspath(d)
    raise SystemExit('noise_split: no shared/bench folder (set --shared)')


def ours(a, seed, path, device=None):
    cmd = [a.render, a.gltf, '-o', path, '--spp', str(a.spp), '--seed', str(seed), '--exr-float', '--quiet',
           '--checkpoint', '0', '--width', str(a.res), '--height', str(a.res), '--verbose'] + a.ours_arg
    if device:
        cmd += ['--device', device]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit('noise_split: %s failed (%d):\n%s' % (' '.join(cmd), r.returncode, r.stderr[-2000:]))
    m = re.search(r' in [0-9]+ passes, ([0-9.]+) s, ([0-9.]+) Msamples/s', r.stdout + r.stderr)
    return {'exr': path, 'seconds_render': float(m.group(1)) if m else None,
            'samples_per_s': float(m.group(2)) * 1e6 if m else None}


def peer(a, variant, spp, seed, name, cache, warmup='auto'):
    js = os.path.join(a.out, name + '.json')
    if cache and os.path.exists(js):
        d = json.load(open(js))
        if os.path.exists(d['exr']):
            return d
    cmd = [sys.executable, os.path.join(a.shared, 'bench', 'run_peer.py'), '--scene', os.path.abspath(a.xml),
           '--spp', str(spp), '--variant', variant, '--seed', str(seed), '--res', str(a.res), '--name', name,
           '--out', a.out, '--warmup', warmup]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit('noise_split: peer failed (%d):\n%s' % (r.returncode, r.stderr[-2000:]))
    d = json.loads(r.stdout.strip().splitlines()[-1])
    json.dump(d, open(js, 'w'))
    return d


def split(a_img, b_img, spp):
    d = a_img - b_img
    dy = d @ Y709
    dc = d - dy[..., None]
    per_pix = (d ** 2).sum(-1)
    keep = per_pix <= np.quantile(per_pix, 0.999)
    out = {}
    for tag, m in (('', np.ones_like(keep)), ('trim_', keep)):
        out[tag + 'var_rgb'] = float(spp * (d[m] ** 2).mean() / 2)
        out[tag + 'var_Y'] = float(spp * (dy[m] ** 2).mean() / 2)
        out[tag + 'var_chroma'] = float(spp * (dc[m] ** 2).mean() / 2)
    # per 16 x 16 block means of the per-pixel variances (ratios of these, median over the
    # blocks: a figure that a few bright-edge pixels do not decide)
    bs = 16
    h, w = (d.shape[0] // bs) * bs, (d.shape[1] // bs) * bs
    blk = lambda x: x[:h, :w].reshape(h // bs, bs, w // bs, bs).mean((1, 3))
    out['_blocks_Y'] = blk(spp * dy ** 2 / 2)
    out['_blocks_chroma'] = blk(spp * (dc ** 2).mean(-1) / 2)
    return out


def errors(a_img, b_img, ref):
    mean = 0.5 * (a_img + b_img)
    return {'rmse': float(np.sqrt(((a_img - ref) ** 2).mean())),
            'rmse_pair_mean': float(np.sqrt(((mean - ref) ** 2).mean())),
            'bias_rgb': [float((mean[..., c].mean() - ref[..., c].mean()) / ref[..., c].mean()) for c in range(3)]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--gltf', required=True)
    ap.add_argument('--xml', required=True)
    ap.add_argument('--name', required=True)
    ap.add_argument('--spp', type=int, default=256)
    ap.add_argument('--res', type=int, default=128)
    ap.add_argument('--out', default='out/chroma')
    ap.add_argument('--label', default='now', help='tag of our build in the file names (e.g. before, after)')
    ap.add_argument('--render', default=os.path.join(HERE, '..', 'build', 'render'))
    ap.add_argument('--ours-arg', action='append', default=[], help='extra argument for our render (repeatable)')
    ap.add_argument('--ours-device', action='append', default=None,
                    help="our render's OpenCL device (repeatable: one row and one set of ratios per device; "
                         "default: render's default device)")
    ap.add_argument('--shared', default=None)
    ap.add_argument('--variant', action='append', default=None,
                    help='peer variant for the noise pair (repeatable: one row and one ratio per variant; '
                         'default llvm_ad_spectral)')
    ap.add_argument('--ref-variant', default='llvm_ad_spectral_polarized')
    ap.add_argument('--ref-spp', type=int, default=1024)
    ap.add_argument('--timing', action='store_true')
    ap.add_argument('--fresh-peer', action='store_true')
    ap.add_argument('--target', type=float, default=0.05)
    ap.add_argument('--timing-rounds', type=int, default=0,
                    help='with --timing: rounds of interleaved timing renders (ours, the peer) for the time ratio')
    ap.add_argument('--timing-spp', type=int, default=None, help='spp of the timing rounds (default --spp)')
    ap.add_argument('--no-peer', action='store_true', help='ours only (ratios left out)')
    ap.add_argument('--reuse', action='store_true', help="reuse our images of this label where they exist (no render)")
    a = ap.parse_args()
    a.shared = a.shared or shared_dir()
    os.makedirs(a.out, exist_ok=True)
    a.out = os.path.abspath(a.out)

    ref_d = peer(a, a.ref_variant, a.ref_spp, 100, 'ref_%s_%d_%d' % (a.name, a.res, a.ref_spp), True, 'no')
    ref = read_rgb(ref_d['exr'])
    res = {'scene': a.name, 'spp': a.spp, 'res': a.res, 'label': a.label, 'ref': ref_d['exr'],
           'ours_args': a.ours_arg}
    runs = {}
    devices = a.ours_device or [None]
    for dev in devices:
        tag = a.label + ('_' + re.sub(r'[^A-Za-z0-9]+', '-', dev) if dev else '')
        paths = [os.path.join(a.out, '%s_%s_%d_%d_s%d.exr' % (a.name, tag, a.res, a.spp, s)) for s in (1, 2)]
        if a.reuse and all(os.path.exists(p) for p in paths):
            o = [{'exr': p, 'seconds_render': None, 'samples_per_s': None} for p in paths]
        else:
            o = [ours(a, s, p, dev) for s, p in zip((1, 2), paths)]
        runs[('ours', dev or 'default')] = o
    variants = a.variant or ['llvm_ad_spectral']
    if not a.no_peer:
        cache = not (a.timing or a.fresh_peer)
        for v in variants:
            runs[('peer', v)] = [peer(a, v, a.spp, s, 'peer_%s_%s_%d_%d_s%d' % (a.name, v, a.res, a.spp, s), cache,
                                      'auto' if a.timing else 'no')
                                 for s in (1, 2)]
    res['ours'] = {}
    res['peers'] = {}
    for (kind, who), (r1, r2) in runs.items():
        A, B = read_rgb(r1['exr']), read_rgb(r2['exr'])
        e = dict(split(A, B, a.spp), **errors(A, B, ref))
        e['mean_rgb'] = [float(v) for v in (0.5 * (A + B)).reshape(-1, 3).mean(0)]
        if a.timing:
            e['samples_per_s'] = r1['samples_per_s']
            e['seconds_render'] = r1['seconds_render']
            if e['seconds_render']:
                e['t_target'] = e['seconds_render'] * (e['rmse'] / a.target) ** 2
        res['ours' if kind == 'ours' else 'peers'][who] = e
    # interleaved timing rounds: render seconds per round of ours on each device and each peer variant
    rounds = []
    if a.timing and a.timing_rounds > 0:
        tspp = a.timing_spp or a.spp
        saved_spp = a.spp
        for k in range(a.timing_rounds):
            secs = {}
            def time_ours():
                a.spp = tspp
                for dev in devices:
                    tag = a.label + ('_' + re.sub(r'[^A-Za-z0-9]+', '-', dev) if dev else '')
                    secs[('ours', dev or 'default')] = ours(
                        a, 1, os.path.join(a.out, '%s_%s_timing.exr' % (a.name, tag)), dev)['seconds_render']
                a.spp = saved_spp
            def time_peer():
                if a.no_peer:
                    return
                for v in variants:
                    secs[('peer', v)] = peer(a, v, tspp, 1, 'peer_%s_%s_timing' % (a.name, v), False,
                                             'auto')['seconds_render']
            for step in ((time_ours, time_peer) if k % 2 == 0 else (time_peer, time_ours)):
                step()
            rounds.append(secs)
        res['timing_rounds'] = [{'%s %s' % kw: t for kw, t in r.items()} for r in rounds]
        res['timing_spp'] = tspp
    # ratios[device][variant]: ours on that device over the peer variant
    res['ratios'] = {}
    for dev, oe in res['ours'].items():
        res['ratios'][dev] = {}
        for v, pe in res['peers'].items():
            r = {k: oe[k] / pe[k] for k in oe if k.startswith(('var', 'trim'))}
            for k in ('Y', 'chroma'):
                r['block_median_' + k] = float(np.median(oe['_blocks_' + k] / pe['_blocks_' + k]))
            if oe.get('t_target') and pe.get('t_target'):
                r['t_target'] = oe['t_target'] / pe['t_target']
            per_round = [rd[('ours', dev)] / rd[('peer', v)] * (oe['rmse'] / pe['rmse']) ** 2
                         for rd in rounds if rd.get(('ours', dev)) and rd.get(('peer', v))]
            if per_round:
                r['t_target_rounds'] = per_round
                r['t_target_interleaved'] = float(np.median(per_round))
            res['ratios'][dev][v] = r
    for e in list(res['ours'].values()) + list(res['peers'].values()):
        for k in [k for k in e if k.startswith('_')]:
            del e[k]

    json.dump(res, open(os.path.join(a.out, '%s_%s.json' % (a.name, a.label)), 'w'), indent=1)
    print('\n%s (%s): %dx%d, %d spp, seeds 1 and 2; per-sample noise variance; reference %s %d spp'
          % (a.name, a.label, a.res, a.res, a.spp, a.ref_variant, a.ref_spp))
    cols = ['var_rgb', 'var_Y', 'var_chroma', 'trim_var_Y', 'trim_var_chroma', 'rmse', 'rmse_pair_mean']
    head = '%-34s' % '' + ''.join('%16s' % c for c in cols) + '   bias R/G/B'
    if a.timing:
        head += '   Msamples/s  t(RMSE %g) s' % a.target
    print(head)
    rows = ([('ours' + ('' if d == 'default' else ' ' + d), e) for d, e in res['ours'].items()]
            + [('peer ' + v, e) for v, e in res['peers'].items()])
    for who, e in rows:
        line = '%-34s' % who + ''.join('%16.5g' % e[c] for c in cols)
        line += '   ' + '/'.join('%+.2f%%' % (100 * b) for b in e['bias_rgb'])
        if a.timing and e.get('samples_per_s'):
            line += '   %10.3f  %12.2f' % (e['samples_per_s'] / 1e6, e.get('t_target', float('nan')))
        print(line)
    for d, rv in res['ratios'].items():
        for v, r in rv.items():
            who = 'ours' + ('' if d == 'default' else ' ' + d) + ' / ' + v
            print('%-34s' % who + ''.join('%16.3f' % r[c] if c in r else '%16s' % '' for c in cols))
            print('%-34s median over 16x16 blocks of the block variance ratio: Y %.3f, chroma %.3f%s'
                  % ('', r['block_median_Y'], r['block_median_chroma'],
                     ('; time to RMSE %g, ours / peer: %.2f' % (a.target, r['t_target'])) if 't_target' in r else ''))
            if 't_target_interleaved' in r:
                pr = r['t_target_rounds']
                print('%-34s time to RMSE %g, ours / peer, interleaved: median %.2f over %d rounds (%.2f-%.2f; %s)'
                      % ('', a.target, r['t_target_interleaved'], len(pr), min(pr), max(pr),
                         ' '.join('%.2f' % x for x in pr)))


if __name__ == '__main__':
    main()
