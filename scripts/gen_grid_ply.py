#!/usr/bin/env python3
"""Writes a binary little-endian PLY grid of ~10^6 triangles (708 x 708 quads, 2 triangles each)
to argv[1]: the file docs/import.md times io::read_ply on."""
import struct, sys, math
n = 708  # grid (n+1)^2 vertices, 2n^2 ≈ 10^6 triangles
nv = (n+1)*(n+1); nf = 2*n*n
with open(sys.argv[1], 'wb') as f:
    f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n" % (nv, nf)).encode())
    vb = bytearray()
    for j in range(n+1):
        for i in range(n+1):
            vb += struct.pack('<fff', i/n, j/n, 0.1*math.sin(i*0.05)*math.cos(j*0.05))
    f.write(vb)
    fb = bytearray()
    for j in range(n):
        for i in range(n):
            a = j*(n+1)+i; b = a+1; c = a+n+1; d = c+1
            fb += struct.pack('<Biii', 3, a, b, d) + struct.pack('<Biii', 3, a, d, c)
    f.write(fb)
print(nf)
