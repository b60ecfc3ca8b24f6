#!/usr/bin/env python3
"""Write the near-round parts BENCHMARKS.md times, as part files on stdout.

  tools/near_circle.py [SEED]            issue 18's near-circle: 1,000 vertices,
                                         r = 50 (1 + 0.01 sin 7a + 0.004 u)
  tools/near_circle.py --hostile N       N vertices, r = 50 (1 + 0.05 u)

u is uniform in [0, 1) from Python's random seeded with SEED (default 3)
or N; coordinates in mm to 6 decimals, as a CAD export writes them.
"""
import math
import random
import sys

args = sys.argv[1:]
if args[:1] == ["--hostile"]:
    n = int(args[1])
    random.seed(n)
    radius = lambda a: 50 * (1 + 0.05 * random.random())
    name = f"hostile near-circle {n}"
else:
    n = 1000
    random.seed(int(args[0]) if args else 3)
    radius = lambda a: 50 * (1 + 0.01 * math.sin(7 * a) + 0.004 * random.random())
    name = "near-circle"
pts = []
for i in range(n):
    a = 2 * math.pi * i / n
    r = radius(a)
    pts.append(f"[{r * math.cos(a):.6f}, {r * math.sin(a):.6f}]")
print(f'name = "{name}"')
print("vertices = [" + ", ".join(pts) + "]")
