#!/usr/bin/python3
# HARDSPHERE - hard-sphere granular dynamics for LAMMPS
# Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
"""The angle of repose of a conical heap (examples/heap/in.heap, in.heap_granular).

Reads the final positions of a heap from a LAMMPS custom dump (columns id x y z radius, the
last snapshot) and measures the slope of its top surface as a profilometer would: on a square
grid of probe points of spacing --bin (equal areas, so that the surface is sampled alike near
the apex and at the foot) the surface is the height of the highest sphere surface above each
point (the floor at --floor). The points are divided into azimuthal sectors about the heap's
axis (the vertical through --center, default the feed axis 0 0), and in each sector the
heights between --lo and --hi times the heap's height (the apex is rounded and the foot curves
out) are fitted against the points' distance r from the axis to a straight line
h = a - r tan(theta) by least squares; the angle of repose is the mean of the sectors' theta,
with the standard error of that mean. Prints per file
    REPOSE: file angle se sectors height spheres
With --set NAME FILE... (repeatable) the files of a set are replicas (different seeds) of one
model: each set's angle is the mean over its replicas plus or minus the standard error of that
mean, and each set is compared with the first (the difference, its combined standard error,
and whether the difference exceeds twice that or --within degrees).

    tools/repose.py heap.dump [--center 0 0 --sectors 8 --bin 0.5 --lo 0.2 --hi 0.8]
    tools/repose.py --set hardsphere hs_*.dump --set granular gran_*.dump [--within 2]
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tool_common import read_dump, run  # noqa: E402


def line_fit(rs, hs):
    """Least-squares slope of h against r."""
    n = len(rs)
    mr, mh = sum(rs) / n, sum(hs) / n
    srr = sum((r - mr) ** 2 for r in rs)
    if srr == 0.0:
        return None
    return sum((r - mr) * (h - mh) for r, h in zip(rs, hs)) / srr


def repose(atoms, center=(0.0, 0.0), sectors=8, dbin=0.5, lo=0.2, hi=0.8, floor=0.0):
    """(mean angle in degrees, its standard error, sectors fitted, heap height)."""
    # the top surface as a profilometer sees it: on a square grid of probe points (spacing
    # dbin, equal areas, so that the surface is sampled alike near the apex and at the foot),
    # the height of the highest sphere surface above each point
    cols = {}
    for x, y, z, r in atoms:
        u, v = (x - center[0]) / dbin, (y - center[1]) / dbin
        rb = r / dbin
        for i in range(math.ceil(u - rb), math.floor(u + rb) + 1):
            for j in range(math.ceil(v - rb), math.floor(v + rb) + 1):
                d2 = ((i - u) ** 2 + (j - v) ** 2) * dbin * dbin
                if d2 <= r * r:
                    h = z + math.sqrt(r * r - d2) - floor
                    if h > cols.get((i, j), -math.inf):
                        cols[(i, j)] = h
    height = max(cols.values())
    pts = [[] for _ in range(sectors)]
    for (i, j), h in cols.items():
        if lo * height <= h <= hi * height:
            cx, cy = i * dbin, j * dbin
            s = min(int((math.atan2(cy, cx) + math.pi) / (2.0 * math.pi) * sectors), sectors - 1)
            pts[s].append((math.hypot(cx, cy), h))
    angles = []
    for p in pts:
        if len(p) < 3:
            continue
        slope = line_fit([q[0] for q in p], [q[1] for q in p])
        if slope is not None:
            angles.append(math.degrees(math.atan(-slope)))
    if not angles:
        raise SystemExit("no sector has three surface columns within the fit window: is it a heap?")
    mean = sum(angles) / len(angles)
    se = (math.sqrt(sum((a - mean) ** 2 for a in angles) / (len(angles) - 1) / len(angles))
          if len(angles) > 1 else float("nan"))
    return mean, se, len(angles), height


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*")
    ap.add_argument("--set", nargs="+", action="append", metavar=("NAME", "FILE"), default=[])
    ap.add_argument("--center", nargs=2, type=float, default=[0.0, 0.0])
    ap.add_argument("--sectors", type=int, default=8)
    ap.add_argument("--bin", type=float, default=0.5)
    ap.add_argument("--lo", type=float, default=0.2)
    ap.add_argument("--hi", type=float, default=0.8)
    ap.add_argument("--floor", type=float, default=0.0)
    ap.add_argument("--within", type=float, default=None,
                    help="also say whether each set's mean is within this many degrees of the first's")
    a = ap.parse_args(argv)
    if a.sectors < 1 or a.bin <= 0.0 or not 0.0 <= a.lo < a.hi <= 1.0:
        ap.error("need --sectors >= 1, --bin > 0 and 0 <= --lo < --hi <= 1")
    if not a.files and not a.set:
        ap.error("give dump files, or --set NAME FILE...")

    def one(path):
        atoms = read_dump(path, ("x", "y", "z", "radius"))[0]
        ang, se, ns, h = repose(atoms, tuple(a.center), a.sectors, a.bin, a.lo, a.hi, a.floor)
        print(f"REPOSE: {path} {ang:.3f} {se:.3f} {ns} {h:.4g} {len(atoms)}")
        return ang

    run(ap, a, one, "angle", " degrees", ".3f")


if __name__ == "__main__":
    main(sys.argv[1:])
