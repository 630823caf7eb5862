#!/usr/bin/python3
# HARDSPHERE - hard-sphere granular dynamics for LAMMPS
# Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
"""Janssen's saturation mass from silo fills (examples/silo/in.silo, in.silo_granular).

Reads the "FILL: batch spheres floor wall height ke" lines of one or more LAMMPS outputs and
fits the floor force against the mass poured in (units of m g) to Janssen's law
    F(m) = M (1 - exp(-m / M)),
M the saturation mass, by least squares over M (the law's one parameter; it has the right
limits F = m for a shallow fill and F = M for a deep one). Prints per file the fills, M with
its standard error (from the fit's curvature and residuals), and, with two files or more, the
relative difference of each M from the first file's. With --set NAME FILE... (repeatable), the
files of each set are replicas (different seeds) of one model: each set's M is given as the
mean over its replicas plus or minus the standard error of that mean, and the sets are compared
(the difference, its combined standard error, and whether it exceeds twice that).

    tools/janssen.py out_hardsphere.txt out_granular.txt [--min-batch 1]
    tools/janssen.py --set hardsphere hs_*.txt --set granular gran_*.txt
"""

import argparse
import math
import sys


def read_fills(path):
    fills = []
    with open(path) as f:
        for line in f:
            if line.startswith("FILL:"):
                p = line.split()
                fills.append((int(p[1]), int(p[2]), float(p[3]), float(p[4]), float(p[5]), float(p[6])))
    return fills


def janssen(m, M):
    return M * (1.0 - math.exp(-m / M))


def fit(ms, fs):
    """Least-squares M of F = M (1 - exp(-m/M)); returns (M, standard error, rms residual)."""
    def sse(M):
        return sum((janssen(m, M) - f) ** 2 for m, f in zip(ms, fs))
    # golden-section search over log M from half the largest force (the law has F <= M) to
    # 1e6 times it
    lo, hi = math.log(max(fs) * 0.5), math.log(max(fs) * 1e6)
    g = (math.sqrt(5.0) - 1.0) / 2.0
    a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    for _ in range(200):
        if sse(math.exp(a)) < sse(math.exp(b)):
            hi = b
        else:
            lo = a
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    M = math.exp(0.5 * (lo + hi))
    n = len(ms)
    rms = math.sqrt(sse(M) / n)
    # standard error from the Jacobian dF/dM
    def dF(m):
        x = m / M
        return 1.0 - math.exp(-x) - x * math.exp(-x)
    jj = sum(dF(m) ** 2 for m in ms)
    se = math.sqrt(sse(M) / max(n - 1, 1) / jj) if jj > 0.0 and n > 1 else float("inf")
    return M, se, rms


def fills_to_fit(path, min_batch):
    """The FILL: lines of path from batch min_batch on (at least two)."""
    fills = [r for r in read_fills(path) if r[0] >= min_batch]
    if len(fills) < 2:
        sys.exit(f"{path}: fewer than two FILL: lines to fit")
    return fills


def fit_fills(fills):
    return fit([float(r[1]) for r in fills], [r[2] for r in fills])


def fit_file(path, min_batch):
    return fit_fills(fills_to_fit(path, min_batch))[0]


def compare_sets(sets, min_batch):
    stats = []
    for s in sets:
        name, files = s[0], s[1:]
        if len(files) < 2:
            sys.exit(f"set {name}: at least two replicas needed")
        Ms = [fit_file(f, min_batch) for f in files]
        n = len(Ms)
        mean = sum(Ms) / n
        sd = math.sqrt(sum((M - mean) ** 2 for M in Ms) / (n - 1))
        se = sd / math.sqrt(n)
        stats.append((name, mean, se))
        print(f"{name}: {n} replicas, M = {mean:.1f} +- {se:.1f} m (replicas: "
              + ", ".join(f"{M:.0f}" for M in Ms) + f"; sd {sd:.1f})")
    ref = stats[0]
    for name, mean, se in stats[1:]:
        d = mean - ref[1]
        dse = math.hypot(se, ref[2])
        verdict = "resolved" if abs(d) > 2.0 * dse else "not resolved"
        print(f"{name} - {ref[0]}: {d:+.1f} +- {dse:.1f} m ({d / ref[1]:+.1%} of {ref[0]}'s, "
              f"2 se = {2.0 * dse / ref[1]:.1%}): {verdict}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="*", help="LAMMPS outputs with FILL: lines")
    ap.add_argument("--set", nargs="+", action="append", default=[], metavar=("NAME", "FILE"),
                    help="a named set of replica outputs")
    ap.add_argument("--min-batch", type=int, default=1, help="first batch used in the fit")
    args = ap.parse_args()
    if args.set:
        compare_sets(args.set, args.min_batch)
        return
    if not args.files:
        ap.error("no files")
    results = []
    for path in args.files:
        fills = fills_to_fit(path, args.min_batch)
        M, se, rms = fit_fills(fills)
        results.append(M)
        print(f"{path}:")
        print("  spheres  floor   wall    floor/weight  height")
        for r in fills:
            print(f"  {r[1]:7d}  {r[2]:6.1f}  {r[3]:6.1f}  {r[2] / r[1]:12.3f}  {r[4]:6.2f}")
        print(f"  saturation mass M = {M:.1f} +- {se:.1f} m (rms misfit {rms:.2f} m g)")
    if len(results) > 1:
        for path, M in zip(args.files[1:], results[1:]):
            print(f"M({path}) / M({args.files[0]}) - 1 = {M / results[0] - 1.0:+.3f}")


if __name__ == "__main__":
    main()
