"""Helpers shared by the Python drivers (examples/seed_monolayer/study.py, bench/, tests/
regression/): the built LAMMPS and plugin, and the thermo table of a LAMMPS log."""
import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))


def build_env():
    """Build what is needed (tools/build.sh) and return (lmp, plugin, hsanalyse) paths."""
    r = subprocess.run(["bash", os.path.join(ROOT, "tools", "build.sh"), os.path.join(ROOT, "build")],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(r.stdout + r.stderr)
    kv = dict(l.split("=", 1) for l in r.stdout.splitlines() if "=" in l)
    build = kv["HARDSPHERE_BUILD"]
    return (os.path.join(kv["LAMMPS_PREFIX"], "bin", "lmp"),
            os.path.join(build, "hardsphereplugin.so"), os.path.join(build, "hsanalyse"))


def thermo_rows(log):
    """The thermo rows of a LAMMPS log (all runs whose header starts with Step Time), as dicts
    by column name, one per step (a step that ends one run and starts the next counts once),
    in step order."""
    rows, cols = {}, None
    for line in log.splitlines():
        w = line.split()
        if w[:2] == ["Step", "Time"]:
            cols = w
            continue
        if cols is None:
            continue
        try:
            vals = [float(x) for x in w]
        except ValueError:
            vals = None
        if vals is not None and len(vals) == len(cols):
            rows[vals[0]] = dict(zip(cols, vals))
        else:
            cols = None
    return [rows[k] for k in sorted(rows)]
