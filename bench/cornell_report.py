#!/usr/bin/env python3
"""Summarises bench/bench_cornell.sh's outputs (out/bench/*.json): per spp the
samples/s and RMSE vs the reference of ours and the peer, our rays/s per stage,
and the time to reach RMSE 0.05 / 0.02 from RMSE ~ c / sqrt(time) (c fitted on
the run with the most spp)."""
import json
import os
import sys

REF_MEANS = (0.23425, 0.14046, 0.05817)  # SCENES.md, 16384-spp llvm_ad_spectral


def load(path):
    with open(path) as f:
        return json.load(f)


def main():
    out, spps = sys.argv[1], [int(s) for s in sys.argv[2:]]
    rows = []
    for spp in spps:
        cmp = load(os.path.join(out, f'compare_{spp}.json'))
        ours = load(os.path.join(out, f'ours_{spp}_time.json'))
        peer = load(os.path.join(out, f'peer_{spp}.json'))
        n = 256 * 256 * spp
        rows.append(dict(spp=spp, ours_wall=ours['wall_s'], ours_frame=ours['frame_s'], load=ours.get('load', '?'),
                         peer_render=peer['seconds_render'], peer_total=peer['seconds_total'],
                         ours_sps=n / ours['frame_s'], peer_sps=peer['samples_per_s'],
                         rmse_ours=cmp['rmse_ours_vs_ref'][3], rmse_peer=cmp['rmse_peer_vs_ref'][3],
                         mean_ours=cmp['mean_ours'][:3], mean_peer=cmp['mean_peer'][:3]))
    print(f"{'spp':>6} {'ours s':>8} {'ours Ms/s':>10} {'RMSE ours':>10} {'*sqrt(spp)':>10} | {'peer s':>8} "
          f"{'peer Ms/s':>10} {'RMSE peer':>10} {'*sqrt(spp)':>10}  load (1/5/15 min)")
    for r in rows:
        q = r['spp'] ** 0.5
        print(f"{r['spp']:6d} {r['ours_frame']:8.2f} {r['ours_sps']/1e6:10.3f} {r['rmse_ours']:10.4f} {r['rmse_ours']*q:10.3f} | "
              f"{r['peer_render']:8.2f} {r['peer_sps']/1e6:10.3f} {r['rmse_peer']:10.4f} {r['rmse_peer']*q:10.3f}  {r['load']}")
    last = rows[-1]
    prof = load(os.path.join(out, 'ours_profile.json'))
    ry = prof['rays']
    print(f"ours rays/s (profiled run, {spps[0]} spp): camera {ry['camera_per_s']/1e6:.2f} M, extension "
          f"{ry['extension_per_s']/1e6:.2f} M, shadow {ry['shadow_per_s']/1e6:.2f} M")
    co = last['rmse_ours'] * last['ours_frame'] ** 0.5
    cp = last['rmse_peer'] * last['peer_render'] ** 0.5
    for target in (0.05, 0.02):
        to, tp = (co / target) ** 2, (cp / target) ** 2
        print(f"time to RMSE {target}: ours {to:.2f} s, peer {tp:.2f} s (ratio ours/peer {to/tp:.2f})")
    # Means: the largest-spp run of ours against the SCENES.md reference means.
    for who in ('ours', 'peer'):
        m = last[f'mean_{who}']
        rel = [(a - b) / b for a, b in zip(m, REF_MEANS)]
        print(f"mean {who} {last['spp']} spp: " + ' '.join(f'{x:.5f}' for x in m) +
              "  vs reference: " + ' '.join(f'{100*x:+.2f}%' for x in rel))


if __name__ == '__main__':
    main()
