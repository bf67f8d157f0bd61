#!/usr/bin/env python3
"""Plot the granular column collapse run-out written by physics_dem_column_collapse.
usage: plot_column_collapse.py build/column_collapse.csv out.png"""
import csv
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
a = [float(r["aspect_ratio"]) for r in rows]
y = [float(r["normalised_runout"]) for r in rows]


def fit(xs, ys):
    lx = [math.log(v) for v in xs]
    ly = [math.log(v) for v in ys]
    n = len(lx)
    sx, sy = sum(lx), sum(ly)
    sxx = sum(v * v for v in lx)
    sxy = sum(u * v for u, v in zip(lx, ly))
    p = (n * sxy - sx * sy) / (n * sxx - sx * sx)
    return p, math.exp((sy - p * sx) / n)


small = [(u, v) for u, v in zip(a, y) if u < 3]
large = [(u, v) for u, v in zip(a, y) if u >= 3]
fig, ax = plt.subplots(figsize=(5, 4))
ax.loglog(a, y, "o", label="rockslide DEM (quasi-2D)")
for part, style in ((small, "-"), (large, "--")):
    p, c = fit(*zip(*part))
    xs = [min(u for u, _ in part) * 0.8, max(u for u, _ in part) * 1.2]
    ax.loglog(xs, [c * v ** p for v in xs], style, label="fit: %.2f a^%.2f" % (c, p))
ax.set_xlabel("aspect ratio a = H0/L0")
ax.set_ylabel("(L_inf - L0) / L0")
ax.set_title("Granular column collapse run-out")
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
