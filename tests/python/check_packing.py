#!/usr/bin/python3
# HARDSPHERE - hard-sphere granular dynamics for LAMMPS
# Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
"""tools/packing.py against lattices of known packing fraction: simple cubic (pi/6) and
face-centred cubic (pi/(3 sqrt 2)) unit spheres in a periodic-looking box, over slabs of whole
lattice periods and, with --bulk, the bed's middle; a half-filled slab; sets compared."""

import math
import os
import subprocess
import sys
import tempfile

root = sys.argv[1]
sys.path.insert(0, os.path.join(root, "tools"))
import packing  # noqa: E402

fails = []


def lattice(kind, n, layers):
    a = 1.0 if kind == "sc" else math.sqrt(2.0)    # touching unit spheres
    basis = [(0, 0, 0)] if kind == "sc" else [(0, 0, 0), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5)]
    atoms = []
    for i in range(n):
        for j in range(n):
            for k in range(layers):
                for b in basis:
                    atoms.append(((i + b[0]) * a, (j + b[1]) * a, 0.5 + (k + b[2]) * a, 0.5))
    return atoms, a


for kind, exact in (("sc", math.pi / 6.0), ("fcc", math.pi / (3.0 * math.sqrt(2.0)))):
    atoms, a = lattice(kind, 6, 8)
    area = (6 * a) ** 2    # (the cells' section: the box from -a/2, whole periods)
    phi = packing.packing([(z, r) for x, y, z, r in atoms], area, 0.5 + 2 * a, 0.5 + 5 * a)
    print(f"{kind}: {phi:.12f} exact {exact:.12f}")
    if abs(phi - exact) > 1e-12:
        fails.append(f"{kind} {phi}")
# a slab half filled: a layer of simple cubic spheres between z = 0 and 1, the slab 0 to 2
atoms, a = lattice("sc", 4, 1)
phi = packing.packing([(z, r) for x, y, z, r in atoms], 16.0, 0.0, 2.0)
if abs(phi - math.pi / 12.0) > 1e-12:
    fails.append(f"half slab {phi}")

with tempfile.TemporaryDirectory() as d:
    def dump(name, atoms, a, n):
        p = os.path.join(d, name)
        with open(p, "w") as f:
            f.write(f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{len(atoms)}\n")
            f.write(f"ITEM: BOX BOUNDS ff ff ff\n{-a / 2} {n * a - a / 2}\n{-a / 2} {n * a - a / 2}\n-1 30\n")
            f.write("ITEM: ATOMS id x y z radius\n")
            for k, (x, y, z, r) in enumerate(atoms):
                f.write(f"{k + 1} {x} {y} {z} {r}\n")
        return p
    sc = [dump(f"sc{k}.dump", *lattice("sc", 6, 10), 6) for k in range(2)]
    fc = [dump(f"fcc{k}.dump", *lattice("fcc", 6, 10), 6) for k in range(2)]
    out = subprocess.run([sys.executable, os.path.join(root, "tools", "packing.py"), "--bulk", "0.2",
                          "--within", "0.01", "--set", "sc"] + sc + ["--set", "fcc"] + fc,
                         capture_output=True, text=True, check=True).stdout
    print(out)
    vals = [float(l.split()[2]) for l in out.splitlines() if l.startswith("PACKING:")]
    comp = [l for l in out.splitlines() if l.startswith("COMPARE:")]
    # (--bulk 0.2 of a 10-layer bed: not whole periods, within 2 % of the lattice's)
    if len(vals) != 4 or abs(vals[0] - math.pi / 6) > 0.02 * math.pi / 6 or \
            abs(vals[2] - math.pi / (3 * math.sqrt(2))) > 0.02 or len(comp) != 1 or "within 0.01: no" not in comp[0]:
        fails.append("bulk / sets: " + out)

if fails:
    print("FAIL: " + "; ".join(fails))
    sys.exit(1)
print("OK")
