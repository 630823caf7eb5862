#!/usr/bin/python3
"""Cost of the seed study's vibration phase (examples/seed_monolayer, 10 % small particles),
hard spheres against LAMMPS's own soft-sphere GRANULAR model, on the same machine and from the
same shaken bed. Not a test: the numbers depend on the machine. Writes bench/out/seed.md.

1. prepare the 10 % bed (in.prepare) and shake it for 1 s with hard spheres (in.shake): the
   common starting state, shaken.restart;
2. hard spheres: the full vibration phase (T_FULL, default 40 s) on 1 core and on 2 MPI ranks;
   1 s more for the observables (mean horizontal speed, kinetic energy, in-plane MSD at 1 s);
3. GRANULAR with steel stiffness (E = 200 GPa) at dt = 2e-7 s: a short run (T_STIFF, default
   0.01 s), its cost extrapolated to T_FULL, its mean horizontal speed and kinetic energy over
   that window against the hard-sphere run's over the same window;
4. GRANULAR softened 1e4 times (E = 20 MPa; the Hertz contact time grows as E^(-2/5), 40 times):
   dt = 8e-6 s for 1 s, with the same observables, the MSD at 1 s included.

Usage: bench/seed_softsphere.py [--quick]   (--quick: T_FULL 4 s, T_STIFF 0.002 s)
"""
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, ".."))
EX = os.path.join(ROOT, "examples", "seed_monolayer")
OUT = os.path.join(HERE, "out", "seed")
QUICK = "--quick" in sys.argv
sys.path.insert(0, os.path.join(ROOT, "tools"))
from hslammps import build_env, thermo_rows  # noqa: E402
T_FULL = 4.0 if QUICK else 40.0
T_STIFF = 0.002 if QUICK else 0.01


LMP, PLUGIN, HSANALYSE = build_env()


def lmp(deck, name, np=1, **var):
    cmd = []
    if np > 1:
        cmd = ["mpirun", "-np", str(np), "--oversubscribe"] + (
            ["--allow-run-as-root"] if os.geteuid() == 0 else [])
    cmd += [LMP, "-in", deck, "-log", f"log.{name}", "-screen", "none", "-var", "hsplugin", PLUGIN]
    for k, v in var.items():
        cmd += ["-var", k, str(v)]
    t = time.time()
    r = subprocess.run(cmd, cwd=OUT, capture_output=True, text=True)
    wall = time.time() - t
    if r.returncode != 0:
        sys.exit(f"{name} failed: " + open(os.path.join(OUT, f"log.{name}")).read()[-2000:])
    return wall, open(os.path.join(OUT, f"log.{name}")).read()


def mean(rows, key, t0=None, t1=None):
    sel = [r[key] for r in rows if (t0 is None or r["Time"] >= t0) and (t1 is None or r["Time"] <= t1)]
    return sum(sel) / len(sel)


def main():
    os.makedirs(OUT, exist_ok=True)
    coeffs = os.path.join(ROOT, "potentials", "murdoch2012.hardsphere")
    prep = os.path.join(OUT, "prepared.restart")
    if not os.path.exists(prep):
        lmp(os.path.join(EX, "in.prepare"), "prepare", nlarge=1063, nsmall=270, coeffs=coeffs,
            out=prep)
    shaken = os.path.join(OUT, "shaken.restart")
    if not os.path.exists(shaken):
        lmp(os.path.join(EX, "in.shake"), "warmup", restart=prep, coeffs=coeffs, T=1.0, tspeed=0.01,
            final=shaken, writefinal=1)
    res = {}
    for np in (1, 2):
        wall, _ = lmp(os.path.join(EX, "in.shake"), f"hs_full_np{np}", np=np, restart=shaken,
                      coeffs=coeffs, T=T_FULL, tspeed=0.01, traj="full.bin")
        res[f"hs_full_np{np}"] = wall
    # observables over 1 s (thermo every 1e-3 s), MSD from the trajectory
    wall, log = lmp(os.path.join(EX, "in.shake"), "hs_1s", restart=shaken, coeffs=coeffs, T=1.0,
                    tspeed=0.01, thermo_dt=0.001, traj="hs_1s.bin")
    hs = thermo_rows(log)
    msd = subprocess.run([HSANALYSE, "msd", "hs_1s.bin", "--plane", "z", "--lags", "all"], cwd=OUT,
                         capture_output=True, text=True, check=True).stdout.splitlines()
    hs_msd1 = float([l for l in msd if not l.startswith("#")][-1].split()[2])
    granular = os.path.join(HERE, "in.seed_granular")
    ws, logs = lmp(granular, "gran_stiff", restart=shaken, soft=1, dt=2e-7, T=T_STIFF, nthermo=50)
    st = thermo_rows(logs)
    wsoft, logsoft = lmp(granular, "gran_soft", restart=shaken, soft=1e4, dt=8e-6, T=1.0,
                         nthermo=1000)
    so = thermo_rows(logsoft)
    w = T_STIFF
    lines = [
        "# Seed study, vibration phase at 10 %: hard spheres against GRANULAR soft spheres", "",
        f"Same machine, same shaken bed (1333 spheres, 1 s of hard-sphere shaking first). "
        f"Hard spheres: dt = 2e-4 s (124 steps per fall), tc 1e-5, vmin 1e-4.", "",
        "| run | time step (s) | simulated (s) | wall (s) | wall for 40 s (s) | ratio to hard spheres |",
        "|---|---|---|---|---|---|"]
    full1 = res["hs_full_np1"] * 40.0 / T_FULL
    lines.append(f"| hard spheres, 1 core | 2e-4 | {T_FULL:g} | {res['hs_full_np1']:.1f} | "
                 f"{full1:.0f} | 1 |")
    lines.append(f"| hard spheres, 2 ranks | 2e-4 | {T_FULL:g} | {res['hs_full_np2']:.1f} | "
                 f"{res['hs_full_np2'] * 40.0 / T_FULL:.0f} | "
                 f"{res['hs_full_np2'] / res['hs_full_np1']:.2f} |")
    lines.append(f"| GRANULAR steel (E 200 GPa), 1 core | 2e-7 | {T_STIFF:g} | {ws:.1f} | "
                 f"{ws * 40.0 / T_STIFF:.0f} | {ws * 40.0 / T_STIFF / full1:.0f} |")
    lines.append(f"| GRANULAR softened (E 20 MPa), 1 core | 8e-6 | 1 | {wsoft:.1f} | "
                 f"{wsoft * 40.0:.0f} | {wsoft * 40.0 / full1:.1f} |")
    lines += ["", "Observables (the same window for each pair):", "",
              "| observable | hard spheres | GRANULAR steel | GRANULAR softened |", "|---|---|---|---|",
              f"| mean horizontal speed over the first {w:g} s (mm/s) | "
              f"{1e3 * mean(hs, 'c_vh', 0, w):.3f} | {1e3 * mean(st, 'c_vh', 0, w):.3f} | "
              f"{1e3 * mean(so, 'c_vh', 0, w):.3f} |",
              f"| kinetic energy over the first {w:g} s (uJ) | {1e6 * mean(hs, 'c_ke', 0, w):.3f} | "
              f"{1e6 * mean(st, 'c_ke', 0, w):.3f} | {1e6 * mean(so, 'c_ke', 0, w):.3f} |",
              f"| mean horizontal speed over 1 s (mm/s) | {1e3 * mean(hs, 'c_vh'):.3f} | | "
              f"{1e3 * mean(so, 'c_vh'):.3f} |",
              f"| kinetic energy over 1 s (uJ) | {1e6 * mean(hs, 'c_ke'):.3f} | | "
              f"{1e6 * mean(so, 'c_ke'):.3f} |",
              f"| in-plane MSD at 1 s (mm^2) | {1e6 * hs_msd1:.4f} | | "
              f"{1e6 * so[-1]['v_msdxy']:.4f} |"]
    text = "\n".join(lines) + "\n"
    open(os.path.join(OUT, "..", "seed.md"), "w").write(text)
    print(text)


if __name__ == "__main__":
    main()
