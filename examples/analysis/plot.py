"""Plot the analysis example's results (run by run.sh): analysis.png."""
import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def table(name):
    return np.loadtxt(name, comments="#", ndmin=2)


def last_frame(dump):
    """Positions, radii and ids of the last frame of a LAMMPS dump."""
    lines = open(dump).read().split("ITEM: TIMESTEP")[-1].splitlines()
    cols = lines[8].split()[2:]
    data = np.array([l.split() for l in lines[9:] if l.strip()], dtype=float)
    return {c: data[:, k] for k, c in enumerate(cols)}


fr = last_frame("traj.dump")
pa = table("psi6_atoms.txt")
order = np.argsort(fr["id"])
psi = dict(zip(pa[:, 0].astype(int), pa[:, 1]))
msd = table("msd.txt")
vh = table("vanhove.txt")
hist = table("strings_hist.txt")
rstar = float(open("vanhove.txt").readline().split("r* = ")[1].split(")")[0])

fig, ax = plt.subplots(2, 2, figsize=(11, 9))
a = ax[0, 0]
c = [psi[int(i)] for i in fr["id"]]
sc = a.scatter(fr["x"], fr["y"], c=c, s=(fr["radius"] * 2 * 7) ** 2, cmap="viridis", vmin=0, vmax=1)
small = fr["radius"] < 0.4
a.scatter(fr["x"][small], fr["y"][small], marker="x", c="red", s=8, label="small disks")
a.set_aspect("equal")
a.set_title("|psi6| (grain boundaries: < 0.7)")
a.legend(loc="upper right", fontsize=7)
fig.colorbar(sc, ax=a, shrink=0.7)
a = ax[0, 1]
m = msd[msd[:, 0] > 0]
a.loglog(m[:, 1], m[:, 2], label="MSD")
a.set_xlabel("lag (timesteps)")
a.set_ylabel("MSD (diameters^2)")
b = a.twinx()
b.semilogx(m[:, 1], m[:, 4], "r", label="alpha2 (2d)")
b.set_ylabel("alpha2", color="r")
a.set_title("MSD over all time origins, non-Gaussian parameter")
a = ax[1, 0]
a.plot(vh[:, 0], vh[:, 1], label="measured P(r) at t*")
a.plot(vh[:, 0], vh[:, 2], "--", label="Gaussian, same <dr^2>")
a.axvline(rstar, color="k", lw=0.8, label="r* = %.3g" % rstar)
a.set_yscale("log")
a.set_xlabel("displacement r")
a.legend(fontsize=8)
a.set_title("self van Hove function")
a = ax[1, 1]
a.bar(hist[:, 0], hist[:, 1])
a.set_yscale("log")
a.set_xlabel("string length")
a.set_ylabel("strings (all origins)")
a.set_title("string-length distribution (mobile: r > r* over t*)")
fig.tight_layout()
fig.savefig("analysis.png", dpi=100)
print("ANALYSIS: wrote analysis.png")
