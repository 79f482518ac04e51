#!/usr/bin/env python3
"""Glass-and-metal variants of the bench's Cornell box, in both formats (ours: glTF, the
peer: Mitsuba XML), for bench/bench_chroma.sh (and the same glass_metal scene as
bench/bench_polarization.sh).

  make_glass_metal_scenes.py CORNELL_DIR OUT_DIR

writes OUT_DIR/<scene>.gltf and OUT_DIR/<scene>.xml for

  glass_metal         small box smooth glass (n 1.5), large box smooth gold (Au)
  rough_glass_copper  small box rough glass (n 1.5, roughness 0.3), large box rough copper
                      (Cu, roughness 0.3)
  rough_gold_copper   small box rough copper (roughness 0.2), large box rough gold (Au,
                      roughness 0.35)

Roughness is glTF's roughnessFactor r; both renderers use GGX with alpha = r^2 (ours:
gj_ggx_alpha; the peer: distribution ggx, alpha r^2, visible-normal sampling). The glass is
KHR_materials_transmission + KHR_materials_volume (a medium mesh with a dielectric boundary)
and the peer's dielectric / roughdielectric int_ior 1.5; the metals GJPT_materials_conductor
and the peer's conductor / roughconductor with the same metal (both tabulated)."""
import json
import os
import shutil
import sys

# scene -> (small box, large box); a box is (kind, metal or None, roughness)
SCENES = {
    'glass_metal': (('glass', None, 0.0), ('metal', 'Au', 0.0)),
    'rough_glass_copper': (('glass', None, 0.3), ('metal', 'Cu', 0.3)),
    'rough_gold_copper': (('metal', 'Cu', 0.2), ('metal', 'Au', 0.35)),
}
BASE = {'Au': [1, 0.78, 0.34, 1], 'Cu': [0.95, 0.64, 0.54, 1]}


def gltf_material(box):
    kind, metal, r = box
    if kind == 'glass':
        return {'name': 'glass_r%g' % r,
                'pbrMetallicRoughness': {'baseColorFactor': [1, 1, 1, 1], 'metallicFactor': 0, 'roughnessFactor': r},
                'extensions': {'KHR_materials_transmission': {'transmissionFactor': 1},
                               'KHR_materials_ior': {'ior': 1.5},
                               'KHR_materials_volume': {'thicknessFactor': 1}}}
    return {'name': '%s_r%g' % (metal, r),
            'pbrMetallicRoughness': {'baseColorFactor': BASE[metal], 'metallicFactor': 1, 'roughnessFactor': r},
            'extensions': {'GJPT_materials_conductor': {'metal': metal}}}


def xml_bsdf(box):
    kind, metal, r = box
    a = r * r
    if kind == 'glass':
        if r == 0:
            return '<bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1.0"/></bsdf>'
        return ('<bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alpha" value="%g"/>'
                '<float name="int_ior" value="1.5"/><float name="ext_ior" value="1.0"/></bsdf>' % a)
    if r == 0:
        return '<bsdf type="conductor"><string name="material" value="%s"/></bsdf>' % metal
    return ('<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="%g"/>'
            '<string name="material" value="%s"/></bsdf>' % (a, metal))


def main():
    src, out = os.path.abspath(sys.argv[1]), sys.argv[2]
    os.makedirs(out, exist_ok=True)
    xml0 = open(os.path.join(src, 'cornell.xml')).read().replace('value="meshes/', 'value="%s/meshes/' % src)
    for name, boxes in SCENES.items():
        g = json.load(open(os.path.join(src, 'cornell.gltf')))
        for b in g['buffers']:   # the buffer next to the new file (relative uri)
            shutil.copyfile(os.path.join(src, b['uri']), os.path.join(out, os.path.basename(b['uri'])))
            b['uri'] = os.path.basename(b['uri'])
        mats = g['materials']
        x = xml0
        for mesh, box in zip(('small-box', 'large-box'), boxes):
            mats.append(gltf_material(box))
            hits = [m for m in g['meshes'] if m['name'] == mesh]
            assert len(hits) == 1, 'cornell.gltf: mesh %s not found' % mesh
            hits[0]['primitives'][0]['material'] = len(mats) - 1
            old = ('<shape type="ply" id="%s">\n        <string name="filename" value="%s/meshes/%s.ply"/>\n'
                   '        <boolean name="face_normals" value="true"/>\n        <ref id="white"/>' % (mesh, src, mesh))
            assert x.count(old) == 1, 'cornell.xml layout changed (%s)' % mesh
            x = x.replace(old, old.replace('<ref id="white"/>', xml_bsdf(box)))
        used = g.setdefault('extensionsUsed', [])
        for e in ('KHR_materials_transmission', 'KHR_materials_ior', 'KHR_materials_volume', 'GJPT_materials_conductor'):
            if e not in used: used.append(e)
        json.dump(g, open(os.path.join(out, name + '.gltf'), 'w'), indent=1)
        open(os.path.join(out, name + '.xml'), 'w').write(x)


if __name__ == '__main__':
    main()
