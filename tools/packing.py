#!/usr/bin/python3
# HARDSPHERE - hard-sphere granular dynamics for LAMMPS
# Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
"""The packing fraction of a settled bed from a LAMMPS custom dump (columns x y z radius, the
last snapshot), exactly: the volume fraction of the spheres in the slab zlo < z < zhi of the
box's horizontal section (--box xlo xhi ylo yhi, default the dump's box bounds), from the
spheres' cross-sections, pi (R^2 - (z - z_i)^2), integrated over the slab. With --bulk f the
slab is the middle of the bed: from f times the bed's height above the floor (--floor) to f
below its top (the highest sphere top). Prints per file
    PACKING: file phi zlo zhi spheres
With --set NAME FILE... (repeatable), replicas: the mean and its standard error per set, and
each set against the first (the difference, its combined standard error, whether within
--within).

    tools/packing.py bed.dump --bulk 0.2
    tools/packing.py --set hardsphere hs_*.dump --set granular gr_*.dump --bulk 0.2 --within 0.01
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tool_common import read_dump, run  # noqa: E402


def slab_volume(z, r, zlo, zhi):
    """The volume of a sphere (centre height z, radius r) between the planes zlo and zhi."""
    a, b = max(zlo, z - r), min(zhi, z + r)
    if b <= a:
        return 0.0
    # integral of pi (r^2 - (s - z)^2) ds from a to b
    f = lambda s: math.pi * (r * r * (s - z) - (s - z) ** 3 / 3.0)
    return f(b) - f(a)


def packing(atoms, area, zlo, zhi):
    return sum(slab_volume(z, r, zlo, zhi) for z, r in atoms) / (area * (zhi - zlo))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*")
    ap.add_argument("--set", nargs="+", action="append", metavar=("NAME", "FILE"), default=[])
    ap.add_argument("--box", nargs=4, type=float, default=None)
    ap.add_argument("--zlo", type=float, default=None)
    ap.add_argument("--zhi", type=float, default=None)
    ap.add_argument("--bulk", type=float, default=None)
    ap.add_argument("--floor", type=float, default=0.0)
    ap.add_argument("--within", type=float, default=None)
    a = ap.parse_args(argv)
    if a.bulk is None and (a.zlo is None or a.zhi is None):
        ap.error("give --zlo and --zhi, or --bulk f")
    if a.bulk is not None and not 0.0 <= a.bulk < 0.5:
        ap.error("--bulk must be >= 0 and < 0.5")
    if not a.files and not a.set:
        ap.error("give dump files, or --set NAME FILE...")

    def one(path):
        atoms, box = read_dump(path, ("z", "radius"))
        bx = a.box or (box[0][0], box[0][1], box[1][0], box[1][1])
        area = (bx[1] - bx[0]) * (bx[3] - bx[2])
        if a.bulk is not None:
            top = max(z + r for z, r in atoms)
            h = top - a.floor
            zlo, zhi = a.floor + a.bulk * h, top - a.bulk * h
        else:
            zlo, zhi = a.zlo, a.zhi
        if not zhi > zlo or area <= 0.0:
            raise SystemExit(f"{path}: empty slab or box")
        phi = packing(atoms, area, zlo, zhi)
        print(f"PACKING: {path} {phi:.5f} {zlo:.4g} {zhi:.4g} {len(atoms)}")
        return phi

    run(ap, a, one, "phi", "", ".5f")


if __name__ == "__main__":
    main(sys.argv[1:])
