# HARDSPHERE - hard-sphere granular dynamics for LAMMPS
# Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
"""Shared by the comparison tools (tools/repose.py, tools/packing.py): the last snapshot of a
LAMMPS custom dump, and replica sets: each set's mean over its replicas with the standard error
of that mean, and each set against the first (the difference, its combined standard error,
whether it exceeds twice that, and optionally whether it is within a stated tolerance)."""

import math


def read_dump(path, need):
    """The last snapshot of a LAMMPS custom dump: (rows of the columns named in need, as floats;
    the box bounds [(lo, hi)] * 3)."""
    with open(path) as f:
        lines = f.read().splitlines()
    box, cols, rows, n = None, None, [], 0
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: NUMBER OF ATOMS"):
            n = int(lines[i + 1])
        elif lines[i].startswith("ITEM: BOX BOUNDS"):
            box = [tuple(float(v) for v in lines[i + 1 + k].split()[:2]) for k in range(3)]
        elif lines[i].startswith("ITEM: ATOMS"):
            cols = lines[i].split()[2:]
            rows = lines[i + 1:i + 1 + n]
            i += n
        i += 1
    if cols is None:
        raise SystemExit(f"{path}: no ITEM: ATOMS section")
    for c in need:
        if c not in cols:
            raise SystemExit(f"{path}: the dump has no column {c} (it has {' '.join(cols)})")
    idx = [cols.index(c) for c in need]
    return [tuple(float(r.split()[k]) for k in idx) for r in rows], box


def mean_se(values):
    n = len(values)
    m = sum(values) / n
    se = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1) / n) if n > 1 else float("nan")
    return m, se


def compare_sets(ap, entries, measure, quantity, unit, fmt, within=None):
    """entries: the --set arguments ([NAME, FILE, ...] lists); measure(path) -> value. Prints a
    SET: line per set and a COMPARE: line per set after the first."""
    sets = []
    for entry in entries:
        if len(entry) < 2:
            ap.error("--set needs a name and at least one file")
        m, se = mean_se([measure(p) for p in entry[1:]])
        sets.append((entry[0], m, se))
        print(f"SET: {entry[0]} {quantity} {m:{fmt}} +- {se:{fmt}}{unit} over {len(entry) - 1} "
              "replicas")
    for name, m, se in sets[1:]:
        n0, m0, se0 = sets[0]
        d, cse = m - m0, math.hypot(se, se0)
        verdict = "resolved" if abs(d) > 2.0 * cse else "not resolved"
        extra = ""
        if within is not None:
            extra = f"; within {within:g}{unit}: {'yes' if abs(d) <= within else 'no'}"
        print(f"COMPARE: {name} - {n0} = {d:+{fmt}}{unit}, combined se {cse:{fmt}}: {verdict}{extra}")


def run(ap, args, measure, quantity, unit, fmt):
    """Measures each of args.files, then the replica sets of args.set (compare_sets)."""
    for path in args.files:
        measure(path)
    compare_sets(ap, args.set, measure, quantity, unit, fmt, args.within)
