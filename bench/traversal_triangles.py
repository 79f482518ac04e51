#!/usr/bin/env python3
"""Writes the triangles of a glTF scene in the traversal kit's global triangle
order (shared/bench/traversal/kitlib.py: scene_triangles) as a flat file that
bench_traversal reads:  "GJTRIS01", uint32 count, uint32 0, then count x 9
float32 (v0, v1, v2), little-endian.
    python3 traversal_triangles.py --kit DIR --scene X.gltf --out tris.bin"""
import argparse
import struct
import sys

ap = argparse.ArgumentParser()
ap.add_argument('--kit', required=True, help='folder of kitlib.py (shared/bench/traversal)')
ap.add_argument('--scene', required=True)
ap.add_argument('--out', required=True)
a = ap.parse_args()
sys.path.insert(0, a.kit)
import numpy as np  # noqa: E402
import kitlib  # noqa: E402

V, F, parts = kitlib.scene_triangles(a.scene)
T = np.ascontiguousarray(V[F.reshape(-1)].reshape(-1, 9), dtype='<f4')
with open(a.out, 'wb') as f:
    f.write(b'GJTRIS01' + struct.pack('<II', len(T), 0))
    f.write(T.tobytes())
print(f'{a.out}: {len(T)} triangles')
