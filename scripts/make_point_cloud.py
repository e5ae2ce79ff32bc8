#!/usr/bin/env python3
"""Writes an XYZ point cloud (x y z r g b, one point a line) of POINTS points (default
2,000,000) spread at random over a bumpy torus 8 units across, without normals, for measuring
the point-cloud load and render (BENCHMARKS.md "Point clouds").

usage: make_point_cloud.py OUT.xyz [POINTS]
"""
import math
import random
import sys


def main():
    out = sys.argv[1]
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 2_000_000
    random.seed(1)
    with open(out, "w") as f:
        for _ in range(count):
            u = random.uniform(0.0, 2.0 * math.pi)
            v = random.uniform(0.0, 2.0 * math.pi)
            r = 1.0 + 0.05 * math.sin(7.0 * u) * math.sin(5.0 * v)
            x = (3.0 + r * math.cos(v)) * math.cos(u)
            z = (3.0 + r * math.cos(v)) * math.sin(u)
            y = r * math.sin(v) + 1.2
            f.write("%.5f %.5f %.5f %d %d %d\n" % (x, y, z, 128 + int(100 * math.cos(u)), 120, 90))


if __name__ == "__main__":
    main()
