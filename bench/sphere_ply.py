#!/usr/bin/env python3
"""Writes a unit UV sphere as a binary little-endian PLY with normals: the viewer benchmark's
1M-triangle mesh. sphere_ply.py OUT.ply [SLICES STACKS]; the default 1024 x 513 gives
1024·(2·513 − 2) = 1,048,576 triangles (the count of bench/raster_bench.cpp)."""
import math
import struct
import sys
from array import array

out = sys.argv[1]
slices = int(sys.argv[2]) if len(sys.argv) > 2 else 1024
stacks = int(sys.argv[3]) if len(sys.argv) > 3 else 513
verts = array("f")
for i in range(stacks + 1):
    theta = math.pi * i / stacks
    st, ct = math.sin(theta), math.cos(theta)
    for j in range(slices + 1):
        phi = 2 * math.pi * j / slices
        x, y, z = st * math.cos(phi), ct, -st * math.sin(phi)
        verts.extend((x, y, z, x, y, z))
faces = bytearray()
tri = struct.Struct("<Biii")
count = 0
row = slices + 1
for i in range(stacks):
    for j in range(slices):
        a, b = i * row + j, (i + 1) * row + j
        if i != 0:           # counter-clockwise seen from outside
            faces += tri.pack(3, a, b, a + 1)
            count += 1
        if i != stacks - 1:
            faces += tri.pack(3, a + 1, b, b + 1)
            count += 1
with open(out, "wb") as f:
    f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(verts) // 6}\n"
             "property float x\nproperty float y\nproperty float z\n"
             "property float nx\nproperty float ny\nproperty float nz\n"
             f"element face {count}\nproperty list uchar int vertex_indices\nend_header\n").encode())
    verts.tofile(f)
    f.write(faces)
print(f"{out}: {len(verts) // 6} vertices, {count} triangles")
