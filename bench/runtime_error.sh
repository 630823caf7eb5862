#!/usr/bin/env bash
# Run time against error for both drift modes of fix nve/hardsphere, at several time steps:
# - in.gravity_gas: 1000 elastic spheres under gravity above a hard floor; error = relative
#   change of the total energy at t = 50 (the dynamics conserves it exactly);
# - in.bouncing_balls: 400 elastic balls bouncing on a floor, never meeting; error = largest
#   deviation of a height at t = 50 from the exact trajectory.
# Writes bench/out/runtime_error.md and bench/out/runtime_error.png. Not a test.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
eval "$(bash "$here/tools/build.sh" "$here/build" | grep -E '^(LAMMPS_PREFIX|HARDSPHERE_BUILD)=')"
mkdir -p "$here/bench/out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$here/bench/in.gravity_gas" "$here/bench/in.bouncing_balls" "$work/"
cd "$work"
for deck in gravity_gas bouncing_balls; do
  for mode in ballistic linear; do
    for dt in ${DTS:-0.005 0.01 0.02 0.05 0.1 0.2}; do
      "$LAMMPS_PREFIX/bin/lmp" -in "in.$deck" -log "$deck.$mode.$dt.log" -screen none \
        -var hsplugin "$HARDSPHERE_BUILD/hardsphereplugin.so" -var mode "$mode" -var dt "$dt" \
        -var tag "$mode.$dt"
    done
  done
done
/usr/bin/python3 - "$here/bench/out" <<'PY'
import glob, re, sys
import numpy as np
out = sys.argv[1]
def bench(log):
    s = open(log).read()
    return dict(re.findall(r"(\w+)=([^ \n]+)", s[s.rindex("BENCH"):]))
rows = []
for log in glob.glob("gravity_gas.*.log"):
    d = bench(log)
    rows.append(("gas", d["mode"], float(d["dt"]), float(d["seconds"]), float(d["energy50"])))
for log in glob.glob("bouncing_balls.*.log"):
    d = bench(log)
    a = np.loadtxt("balls.%s.%s.txt" % (d["mode"], d["dt"]), skiprows=9)
    h = 1.0 + 9.0 * (a[:, 0] - 1) / 399.0
    P = 2.0 * np.sqrt(2.0 * h)
    gap = h - 0.5 * (((50.0 + P / 2) % P) - P / 2) ** 2
    rows.append(("balls", d["mode"], float(d["dt"]), float(d["seconds"]),
                 float(np.abs(a[:, 3] - 0.5 - gap).max())))
rows.sort()
with open(out + "/runtime_error.md", "w") as f:
    f.write("| scene | drift | dt | seconds | error |\n|---|---|---|---|---|\n")
    for r in rows:
        f.write("| %s | %s | %g | %.2f | %.2e |\n" % r)
print(open(out + "/runtime_error.md").read())
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
labels = {"gas": "gas above a floor: relative energy error at t = 50",
          "balls": "bouncing balls: largest height error at t = 50"}
for k, scene in enumerate(("gas", "balls")):
    for mode, mk in (("ballistic", "o-"), ("linear", "s--")):
        rs = sorted([r for r in rows if r[0] == scene and r[1] == mode], key=lambda r: r[2])
        ax[k].loglog([r[3] for r in rs], [max(r[4], 1e-17) for r in rs], mk, label=mode + " drift")
        for r in rs:
            ax[k].annotate("%g" % r[2], (r[3], max(r[4], 1e-17)), fontsize=7)
    ax[k].set_xlabel("run time (s)")
    ax[k].set_ylabel("error")
    ax[k].set_title(labels[scene], fontsize=9)
    ax[k].legend()
fig.suptitle("Run time against error (point labels: time step)")
fig.tight_layout()
fig.savefig(out + "/runtime_error.png", dpi=110)
PY
