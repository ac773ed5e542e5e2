#!/usr/bin/env python3
"""Writes scenes/cornell-mcguire.pbrt, a pbrt-v4 scene of McGuire's Cornell box, from its OBJ/MTL
(assets/cornell-box/mcguire/) and the camera and settings of scenes/cornell-mcguire.json.

One trianglemesh per material (faces fanned as Candela's OBJ reader fans them, winding kept, so
each face's front is the same), diffuse materials with the MTL's Kd, and the light's faces under
a one-sided AreaLightSource "diffuse" with L = its Ke. `Scale -1 1 1` before LookAt makes pbrt's
left-handed camera show the box as a right-handed renderer does (red wall on the left).
Usage: scripts/cornell_obj_to_pbrt.py > scenes/cornell-mcguire.pbrt
"""
import os
import sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
base = os.path.join(root, "assets", "cornell-box", "mcguire", "CornellBox-Original")

kd, ke = {}, {}
cur = None
for line in open(base + ".mtl"):
    w = line.split("#")[0].split()
    if not w:
        continue
    if w[0] == "newmtl":
        cur = w[1]
    elif w[0] == "Kd":
        kd[cur] = [float(x) for x in w[1:4]]
    elif w[0] == "Ke":
        ke[cur] = [float(x) for x in w[1:4]]

verts, faces, order = [], {}, []
cur = None
for line in open(base + ".obj"):
    w = line.split()
    if not w:
        continue
    if w[0] == "v":
        verts.append([float(x) for x in w[1:4]])
    elif w[0] == "usemtl":
        cur = w[1]
        if cur not in faces:
            faces[cur] = []
            order.append(cur)
    elif w[0] == "f":
        idx = [int(t.split("/")[0]) for t in w[1:]]
        idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
        for k in range(1, len(idx) - 1):
            faces[cur].append((idx[0], idx[k], idx[k + 1]))

out = sys.stdout
out.write("# McGuire's Cornell box (CornellBox-Original.obj) as a pbrt-v4 scene, written by\n"
          "# scripts/cornell_obj_to_pbrt.py; the camera and settings of cornell-mcguire.json.\n")
out.write('Scale -1 1 1\nLookAt 0 1 3.9  0 1 0  0 1 0\nCamera "perspective" "float fov" [ 40 ]\n')
out.write('Film "rgb" "integer xresolution" [ 256 ] "integer yresolution" [ 256 ]\n'
          '    "string filename" [ "cornell-mcguire.exr" ]\n')
out.write('Sampler "sobol" "integer pixelsamples" [ 256 ]\n')
out.write('Integrator "path" "integer maxdepth" [ 64 ]\n')
out.write('PixelFilter "box" "float xradius" [ 0.5 ] "float yradius" [ 0.5 ]\n\nWorldBegin\n\n')
for m in order:
    out.write('MakeNamedMaterial "%s" "string type" [ "diffuse" ] "rgb reflectance" [ %g %g %g ]\n'
              % ((m,) + tuple(kd[m])))
for m in order:
    used = sorted({i for f in faces[m] for i in f})
    remap = {v: k for k, v in enumerate(used)}
    out.write("\nAttributeBegin\n" if any(ke.get(m, [0])) else "\n")
    out.write('NamedMaterial "%s"\n' % m)
    if any(ke.get(m, [0])):
        out.write('AreaLightSource "diffuse" "rgb L" [ %g %g %g ]\n' % tuple(ke[m]))
    out.write('Shape "trianglemesh"\n    "point3 P" [ %s ]\n    "integer indices" [ %s ]\n'
              % (" ".join("%g %g %g" % tuple(verts[v]) for v in used),
                 " ".join("%d %d %d" % tuple(remap[i] for i in f) for f in faces[m])))
    if any(ke.get(m, [0])):
        out.write("AttributeEnd\n")
