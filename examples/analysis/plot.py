"""Plot the analysis example's results (run by run.sh, in its output folder): analysis.png.

Every axis carries its quantity and unit (LJ units: lengths in large-disk diameters d, times in
the LJ time unit tau), the disks are drawn to scale (circles of their radii), 300 dpi. Without
t* (alpha2 has no interior maximum) the van Hove and string panels say so instead of plotting.
"""
import os

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle


def table(name):
    return np.loadtxt(name, comments="#", ndmin=2)


def last_frame(dump):
    """Positions, radii and ids of the last frame of a LAMMPS dump."""
    lines = open(dump).read().split("ITEM: TIMESTEP")[-1].splitlines()
    cols = lines[8].split()[2:]
    data = np.array([l.split() for l in lines[9:] if l.strip()], dtype=float)
    return {c: data[:, k] for k, c in enumerate(cols)}


DT = 0.05    # the deck's time step (tau): the dump's times are time steps
fr = last_frame("traj.dump")
pa = table("psi6_atoms.txt")
psi = dict(zip(pa[:, 0].astype(int), pa[:, 1]))
msd = table("msd.txt")
has_tstar = os.path.exists("vanhove.txt")

fig, ax = plt.subplots(2, 2, figsize=(12, 9.5))
a = ax[0, 0]
c = np.array([psi[int(i)] for i in fr["id"]])
disks = PatchCollection([Circle((x, y), r) for x, y, r in zip(fr["x"], fr["y"], fr["radius"])],
                        cmap="viridis", linewidths=0.0)
disks.set_array(c)
disks.set_clim(0, 1)
a.add_collection(disks)
small = fr["radius"] < 0.4
a.add_collection(PatchCollection([Circle((x, y), r) for x, y, r in
                                  zip(fr["x"][small], fr["y"][small], fr["radius"][small])],
                                 facecolors="none", edgecolors="red", linewidths=0.6))
a.plot([], [], "o", mfc="none", mec="red", label="small disks (2/3 d)")
a.set_xlim(fr["x"].min() - 1, fr["x"].max() + 1)
a.set_ylim(fr["y"].min() - 1, fr["y"].max() + 1)
a.set_aspect("equal")
a.set_xlabel("x (d)")
a.set_ylabel("y (d)")
a.set_title("bond-orientational order |psi6| of the last frame\n(grain boundaries: |psi6| < 0.7)")
a.legend(loc="upper right", fontsize=7)
cb = fig.colorbar(disks, ax=a, shrink=0.7)
cb.set_label("|psi6|")

a = ax[0, 1]
m = msd[msd[:, 0] > 0]
a.loglog(m[:, 1] * DT, m[:, 2], "b", label="MSD")
a.set_xlabel("lag time (tau)")
a.set_ylabel("mean-squared displacement (d^2)", color="b")
b = a.twinx()
b.semilogx(m[:, 1] * DT, m[:, 4], "r", label="alpha2 (2d)")
b.set_ylabel("non-Gaussian parameter alpha2", color="r")
if has_tstar:
    ts = float(open("tstar.txt").read().split()[1]) * DT
    b.axvline(ts, color="k", lw=0.8, ls=":", label="t* = %.4g tau" % ts)
lines = a.get_lines() + b.get_lines()
a.legend(lines, [l.get_label() for l in lines], fontsize=8, loc="upper left")
a.set_title("MSD over all time origins and non-Gaussian parameter")

if has_tstar:
    vh = table("vanhove.txt")
    hist = table("strings_hist.txt")
    rstar = float(open("vanhove.txt").readline().split("r* = ")[1].split(")")[0])
    a = ax[1, 0]
    a.plot(vh[:, 0], vh[:, 1], label="measured P(r) at t*")
    a.plot(vh[:, 0], vh[:, 2], "--", label="Gaussian, same <dr^2>")
    a.axvline(rstar, color="k", lw=0.8, label="r* = %.3g d" % rstar)
    a.set_yscale("log")
    a.set_ylim(bottom=0.1 * vh[vh[:, 1] > 0, 1].min())
    a.set_xlabel("displacement r over t* (d)")
    a.set_ylabel("probability density P(r) (1/d)")
    a.legend(fontsize=8)
    a.set_title("self van Hove function at t*")
    a = ax[1, 1]
    a.bar(hist[:, 0], hist[:, 1])
    a.set_yscale("log")
    a.set_xlabel("string length (particles)")
    a.set_ylabel("number of strings (all origins)")
    a.set_title("string-length distribution (mobile: r > r* over t*)")
else:
    for a in ax[1]:
        a.axis("off")
        a.text(0.5, 0.5, "alpha2 has no interior maximum:\nno t*, so no van Hove function\n"
               "or strings at t*", ha="center", va="center", transform=a.transAxes)
fig.tight_layout()
fig.savefig("analysis.png", dpi=300)
print("ANALYSIS: wrote analysis.png")
