#!/usr/bin/python3
# HARDSPHERE - hard-sphere granular dynamics for LAMMPS
# Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
"""tools/repose.py against heaps of known slope: a cone's rough surface layer on columns of
spheres (z = H - r tan(theta)), off the feed axis, with strays on the floor around it as a
poured heap leaves them, give theta back to a degree; a flat layer
has no slope; replica sets are compared on twice their combined standard error."""

import math
import os
import random
import subprocess
import sys
import tempfile

root = sys.argv[1]
tool = os.path.join(root, "tools", "repose.py")
sys.path.insert(0, os.path.join(root, "tools"))
import repose  # noqa: E402


def cone(theta_deg, height, center, seed):
    """A heap's spheres (unit diameter; overlaps do not matter to the tool): a rough surface
    layer, tops 0 to 0.3 D below z = H - r tan(theta), at random places (2 per unit area), each
    on a column of spheres 1 D apart down to the floor, as in a dense heap's layers."""
    rng = random.Random(seed)
    t = math.tan(math.radians(theta_deg))
    rmax = (height - 1.0) / t
    atoms = []
    for _ in range(int(2.0 * math.pi * rmax * rmax)):
        r, phi = rmax * math.sqrt(rng.random()), rng.uniform(-math.pi, math.pi)
        x, y = r * math.cos(phi), r * math.sin(phi)
        z = height - r * t - 0.3 * rng.random() - 0.5
        while z >= 0.5:
            atoms.append((x, y, z, 0.5))
            z -= 1.0
    for _ in range(40):    # strays on the floor beyond the foot
        r, phi = rng.uniform(rmax + 1.0, rmax + 5.0), rng.uniform(-math.pi, math.pi)
        atoms.append((r * math.cos(phi), r * math.sin(phi), 0.5, 0.5))
    return [(x + center[0], y + center[1], z, rad) for x, y, z, rad in atoms]


def write_dump(path, atoms):
    with open(path, "w") as f:
        f.write(f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{len(atoms)}\n")
        f.write("ITEM: BOX BOUNDS ff ff ff\n-50 50\n-50 50\n-1 40\n")
        f.write("ITEM: ATOMS id x y z radius\n")
        for i, (x, y, z, r) in enumerate(atoms):
            f.write(f"{i + 1} {x} {y} {z} {r}\n")


fails = []
for theta, height, center in ((20.0, 8.0, (0.0, 0.0)), (30.0, 10.0, (1.5, -2.0)),
                              (38.0, 12.0, (0.0, 0.0))):
    atoms = cone(theta, height, center, 7)
    ang, se, ns, h = repose.repose(atoms, center=center)
    print(f"cone {theta}: measured {ang:.3f} +- {se:.3f} over {ns} sectors, height {h:.3f}")
    if abs(ang - theta) > 1.0 or ns != 8 or not se < 1.0:
        fails.append(f"cone {theta}: {ang}")
    # the axis off by a diameter still gives the angle to 1.5 degrees
    off = repose.repose(atoms, center=(center[0] + 1.0, center[1]))[0]
    if abs(off - theta) > 1.5:
        fails.append(f"cone {theta}, axis off by 1: {off}")

# a flat layer is no heap: its surface has no slope (or nothing to fit)
flat = [(i + 0.5, j + 0.5, 0.5, 0.5) for i in range(-5, 5) for j in range(-5, 5)]
try:
    ang = repose.repose(flat)[0]
    print(f"flat layer: {ang:.3f}")
    if abs(ang) > 3.0:
        fails.append(f"flat layer measured as a heap of {ang} degrees")
except SystemExit:
    pass

with tempfile.TemporaryDirectory() as d:
    paths = {}
    for name, theta in (("a", 25.0), ("b", 25.0), ("c", 32.0)):
        for seed in (1, 2, 3):
            p = os.path.join(d, f"{name}{seed}.dump")
            write_dump(p, cone(theta, 9.0, (0.0, 0.0), seed))
            paths.setdefault(name, []).append(p)
    out = subprocess.run([sys.executable, tool, "--set", "a"] + paths["a"] + ["--set", "b"] +
                         paths["b"] + ["--set", "c"] + paths["c"] + ["--within", "2"],
                         capture_output=True, text=True, check=True).stdout
    print(out)
    comp = [l for l in out.splitlines() if l.startswith("COMPARE:")]
    if len(comp) != 2 or "within 2 degrees: yes" not in comp[0] or \
            "within 2 degrees: no" not in comp[1] or ": resolved" not in comp[1]:
        fails.append("set comparison: " + " | ".join(comp))

if fails:
    print("FAIL: " + "; ".join(fails))
    sys.exit(1)
print("OK")
