#!/usr/bin/python3
"""The shaken bidisperse monolayer study of Murdoch et al. 2012 (Icarus 219, 321), run with
LAMMPS and the HARDSPHERE plugin, analysed with hsanalyse, summarised and plotted.

Usage (from anywhere; tools/run-example.sh seed_monolayer runs the default):

    study.py [--full] [--study NAME ...] [--np N] [--out DIR] [--T SECONDS]

Studies (Table 5 and sections 5-6 of the paper):
    baseline     small-particle concentrations 3, 5, 7, 10 % (default run: 3 and 10 %)
    restitution  the restitution sets of Table 5 (10 %), MSD regimes (Fig. 8)
    timestep     130 to 6500 steps to fall one diameter (10 %)
    sampling     output rate 250 to 1250 frames per second (10 %): the analyses against the
                 camera's 125
    tc           the TC-model time 1e-5 (default) down to 3e-7 s (10 %): how much the
                 collisions made elastic in dense clusters matter
    gravity      external gravity 0.01 to 10 g (10 %; Fig. 11)
    selfgravity  no external gravity, inter-particle gravity, density swept to 1e14 kg/m^3
                 (Fig. 12; fix gravity/tree, direct sum)

Independent runs go --jobs at a time (default: the cores divided by --np). Without --full the
default is the baseline at 3 % and 10 % for 4 s of shaking (a few minutes on
2 cores); --full runs every study above (self-gravity included: about 40 s of wall time per
simulated second on one core, 7 densities) with 3 replicas per point, every concentration for
40 s, as the paper. --study selects studies (each
at the chosen duration). Every run writes its LAMMPS log, trajectory and analyses under
OUT/<run>/; the study writes OUT/summary.csv, OUT/summary.md and PNG plots.
"""
import argparse
import csv
import math
import os
import shutil
import struct
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
G0 = 9.8
sys.path.insert(0, os.path.join(ROOT, "tools"))
from hslammps import build_env  # noqa: E402

# the trajectory of every run: LAMMPS's binary dump (hsanalyse reads it as it reads text
# dumps; formatting text was 7 % of a run's time)
TRAJ = "traj.bin"

# Table 2 of the paper: small-particle share of the covered area (%), total coverage (%),
# number of particles
TABLE2 = {3: (2.91, 83.76, 1247), 5: (4.84, 83.85, 1277), 7: (6.89, 83.83, 1307),
          10: (10.16, 83.63, 1352)}

# Table 5: (steps per fall, particle e_n, particle e_t, wall e_n, wall e_t); the baseline first
TABLE5 = [(130, 0.5, 0.9, 0.9, 0.9), (130, 0.1, 0.1, 0.1, 0.1), (130, 0.5, 0.5, 0.5, 0.5),
          (130, 0.9, 0.9, 0.9, 0.9), (130, 0.5, 0.1, 0.1, 0.1), (130, 0.9, 0.1, 0.1, 0.1),
          (130, 0.1, 0.5, 0.5, 0.5), (130, 1.0, 0.5, 0.5, 0.5), (130, 0.1, 0.9, 0.9, 0.9),
          (130, 0.1, 0.5, 0.1, 0.1), (130, 0.1, 0.9, 0.1, 0.1), (130, 0.5, 0.1, 0.5, 0.5),
          (130, 0.5, 1.0, 0.5, 0.5), (130, 0.9, 0.1, 0.9, 0.9), (130, 0.9, 0.5, 0.9, 0.9),
          (130, 0.1, 0.1, 0.5, 0.1), (130, 0.1, 0.1, 0.9, 0.1), (130, 0.5, 0.5, 0.1, 0.5),
          (130, 0.5, 0.5, 1.0, 0.5), (130, 0.9, 0.9, 0.1, 0.9), (130, 0.9, 0.9, 0.5, 0.9),
          (130, 0.1, 0.1, 0.1, 0.5), (130, 0.1, 0.1, 0.1, 0.9),
          # the wall e_t sweeps and the five sets near measured steel and glass values
          (130, 0.5, 0.5, 0.5, 0.1), (130, 0.5, 0.5, 0.5, 1.0), (130, 0.9, 0.9, 0.9, 0.1),
          (130, 0.9, 0.9, 0.9, 0.5), (130, 0.4, 0.4, 0.6, 0.6), (130, 0.3, 0.9, 0.7, 0.95),
          (130, 0.3, 0.6, 0.5, 0.5), (130, 0.4, 0.8, 0.3, 0.95), (130, 0.8, 0.9, 0.6, 0.95)]
# the paper runs its time-step series (217 to 6500 steps per fall) with this set
TIMESTEP_COEFFS = (0.8, 0.9, 0.6, 0.95)
# Fig. 8: the two extreme cases A (cage broken early) and B (jammed longer)
CASE_A = (0.1, 0.5, 0.5, 0.5)
CASE_B = (0.9, 0.9, 0.9, 0.9)
# time steps per vibration cycle (dt = 1/(125 ncycle)); steps to fall one large diameter
# from rest = sqrt(2 * 3 mm / g) * 125 * ncycle: 40 -> 124, 70 -> 217, 210 -> 650,
# 420 -> 1300, 2100 -> 6500: the paper's set of 130, 217, 650, 1300, 6500 (its 130 taken as 124,
# the baseline's 40 steps per cycle, which every output rate divides)
NCYCLES = [40, 70, 210, 420, 2100]
GRAVITIES = [0.01, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0]  # in units of 9.8 m/s^2
# output rates (frames per second), the paper's 125, 250, 417, 650, 1250 as whole numbers of the
# baseline's steps (5000 per second): 40, 20, 12, 8 and 4 steps per frame, so 417 is 416.7 and
# 650 is 625 (7.7 steps per frame cannot be)
FPS = [125, 250, 5000 / 12, 625, 1250]
# the TC model's time (s): collisions of a sphere closer than this to its previous one are elastic
TCS = [3e-6, 1e-6, 3e-7]
DENSITIES = [7e3, 1e6, 1e8, 1e10, 1e12, 1e13, 1e14]
G_NEWTON = 6.674e-11    # m^3 kg^-1 s^-2


def counts(conc, reading="coverage"):
    """Numbers of large and small spheres for a concentration of Table 2. The paper is not
    consistent: "coverage" takes the small share of the covered area and the total coverage of
    the 100 mm x 100 mm box as it gives them (19 spheres fewer than its counts in every case);
    "table2" takes its total counts (1247, 1277, 1307, 1352: about 85 % coverage) with the same
    small share of the covered area."""
    cs, cov, total = TABLE2[conc]
    f = cs / 100.0
    if reading == "table2":
        # nsmall As / (nsmall As + nlarge Al) = f with nsmall + nlarge = total
        ratio = f * 2.25 / (1.0 - f)    # nsmall / nlarge (Al / As = 2.25)
        nlarge = round(total / (1.0 + ratio))
        return nlarge, total - nlarge
    covered = cov / 100.0 * 0.1 * 0.1
    nsmall = round(f * covered / (math.pi * 0.001**2))
    nlarge = round((1 - f) * covered / (math.pi * 0.0015**2))
    return nlarge, nsmall


def coeff_file(path, en, et, wen, wet):
    with open(path, "w") as f:
        f.write("# written by study.py: particles e_n e_t, walls e_n e_t\n")
        f.write(f"steel steel {en} {et}\nsteel wall {wen} {wet}\n")


PROGRESS_S = 15    # seconds between progress lines of a running LAMMPS job


def aggregate(rows):
    """One row per point of a study from its replicas (runs named NAME_rK): every number that
    varies between the replicas as its mean, with its standard error in KEY_se; 'replicas' the
    count, 'run' the point's name, 'run_dirs' its replicas' folders. A key some replica lacks (no
    t* there) is the mean of the others, with KEY_n their count."""
    groups = {}
    for r in rows:
        groups.setdefault(r.get("point", r["run"]), []).append(r)
    out = []
    for name, rs in groups.items():
        a = dict(rs[0])
        a["run"] = name
        a["run_dirs"] = [r["run"] for r in rs]
        a["replicas"] = len(rs)
        keys = {k for r in rs for k in r}
        for k in keys:
            vals = [r[k] for r in rs if isinstance(r.get(k), (int, float))
                    and not isinstance(r.get(k), bool) and math.isfinite(r[k])]
            if not vals or k in ("seed", "replica"):
                continue
            if len(vals) < len(rs):
                a[k + "_n"] = len(vals)
            a[k] = float(np.mean(vals))
            if len(vals) > 1 and np.std(vals) > 0:
                a[k + "_se"] = float(np.std(vals, ddof=1) / math.sqrt(len(vals)))
            elif len(vals) == 1 and len(rs) > 1:
                a[k + "_se"] = float("nan")    # one value: no error to give
        if any("tstar_note" in r for r in rs):
            a["tstar_note"] = f"no t* in {sum('tstar_note' in r for r in rs)} of {len(rs)} replicas"
        out.append(a)
    return out


def alpha2_peak(lag, alpha2, lo, hi):
    """Index of t*, the interior maximum of alpha2 over the lags in [lo, hi] (above its values
    at both ends of that window), or None when alpha2 has none there (it falls or rises
    throughout, or peaks at an end): the same rule as hsanalyse's (hs_msd.h alpha2_peak)."""
    win = np.flatnonzero((lag >= lo) & (lag <= hi) & np.isfinite(alpha2))
    if len(win) < 3:
        return None
    k = int(win[np.argmax(alpha2[win])])
    if win[0] < k < win[-1] and alpha2[k] > max(alpha2[win[0]], alpha2[win[-1]]):
        return k
    return None


class Runner:
    def __init__(self, args):
        self.args = args
        self.out = os.path.abspath(args.out)
        os.makedirs(self.out, exist_ok=True)
        self.lmp, self.plugin, self.hsanalyse = build_env()
        self.rows = []
        self.t0 = time.time()

    def lammps(self, deck, rundir, variables, log, fatal=True):
        cmd = []
        if self.args.np > 1:
            cmd = ["mpirun", "-np", str(self.args.np), "--oversubscribe"]
            if os.geteuid() == 0:
                cmd.append("--allow-run-as-root")
        cmd += [self.lmp, "-in", os.path.join(HERE, deck), "-log", log, "-screen", "none",
                "-var", "hsplugin", self.plugin]
        for k, v in variables.items():
            cmd += ["-var", k, str(v)]
        t = time.time()
        # LAMMPS runs with -screen none: a progress line every PROGRESS_S seconds from its log
        # (simulated time, rate, and the time left when the run's length is known), one at the end
        p = subprocess.Popen(cmd, cwd=rundir, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
        target = float(variables["T"]) if "T" in variables else None
        while True:
            try:
                stdout, stderr = p.communicate(timeout=PROGRESS_S)
                break
            except subprocess.TimeoutExpired:
                self.progress(deck, rundir, log, t, target, final=False)
        self.progress(deck, rundir, log, t, target, final=True)
        r = subprocess.CompletedProcess(cmd, p.returncode, stdout, stderr)
        if r.returncode != 0:
            path = os.path.join(rundir, log)
            tail = open(path).read().splitlines()[-3:] if os.path.exists(path) else []
            msg = f"LAMMPS failed in {rundir} ({deck}):\n" + "\n".join(tail) + r.stderr
            if fatal:
                sys.exit(msg)
            print(msg, flush=True)
            return None
        return time.time() - t

    @staticmethod
    def simulated(path):
        """(first, last) simulated time of the thermo lines of a LAMMPS log, or None."""
        if not os.path.exists(path):
            return None
        col, first, last = None, None, None
        for line in open(path, errors="replace"):
            w = line.split()
            if w and w[0] == "Step":
                col = w.index("Time") if "Time" in w else None
            elif col is not None and len(w) > col and w[0].isdigit():
                try:
                    v = float(w[col])
                except ValueError:
                    continue
                first = v if first is None else first
                last = v
        return None if first is None else (first, last)

    def progress(self, deck, rundir, log, t0, target, final):
        wall = time.time() - t0
        sim = self.simulated(os.path.join(rundir, log))
        name = f"{os.path.relpath(rundir, self.out)} ({deck})"
        if sim is None:
            print(f"  {name}: {'done' if final else 'setting up'} after {wall:.0f} s", flush=True)
            return
        done = sim[1] - sim[0]
        rate = done / wall if wall > 0 else 0.0
        msg = f"  {name}: {'done, ' if final else ''}{done:.3g} s simulated"
        if target and not final:
            msg += f" of {target:g}"
        msg += f" in {wall:.0f} s ({rate:.3g} simulated s per second)"
        if target and not final and rate > 0:
            msg += f", about {max(0.0, target - done) / rate:.0f} s left"
        print(msg, flush=True)

    def prepare(self, conc, seed):
        """The prepared monolayer of one concentration (reused by every run that needs it). A
        random monolayer can jam before the side walls reach the final box (the collision rate
        then diverges and LAMMPS stops with an error): the preparation is then repeated from
        another random start, at most three times, and the seed used is reported."""
        tag = "" if self.args.counts == "coverage" else "_table2"
        d = os.path.join(self.out, "prepare", f"c{conc:02d}_s{seed}{tag}")
        os.makedirs(d, exist_ok=True)
        restart = os.path.join(d, "prepared.restart")
        if not os.path.exists(restart):
            nl, ns = counts(conc, self.args.counts)
            for attempt in range(3):
                s = seed + 1000 * attempt
                print(f"[{self.clock()}] preparing {conc} %: {nl} large + {ns} small spheres "
                      f"(seed {s})", flush=True)
                ok = self.lammps("in.prepare", d, {"nlarge": nl, "nsmall": ns, "seed": s,
                                                   "coeffs": os.path.join(
                                                       ROOT, "potentials", "murdoch2012.hardsphere"),
                                                   "out": restart},
                                 f"log.prepare.{s}", fatal=attempt == 2)
                if ok is not None:
                    open(os.path.join(d, "seed_used"), "w").write(f"{s}\n")
                    break
        return restart

    def clock(self):
        s = int(time.time() - self.t0)
        return f"{s // 60:3d}:{s % 60:02d}"

    def shake(self, name, conc=10, seed=2012, coeffs=(0.5, 0.9, 0.9, 0.9), ncycle=40, fps=125,
              gz=G0, rho=7000.0, selfgrav=0, tc=1e-5, T=None, study="baseline"):
        T = T if T is not None else self.args.T
        d = os.path.join(self.out, name)
        os.makedirs(d, exist_ok=True)
        restart = self.prepare(conc, seed)
        used = os.path.join(os.path.dirname(restart), "seed_used")
        prep_seed = int(open(used).read()) if os.path.exists(used) else seed
        cf = os.path.join(d, "coeffs.hardsphere")
        coeff_file(cf, *coeffs)
        print(f"[{self.clock()}] {name}: {T} s of shaking", flush=True)
        wall = self.lammps("in.shake", d, {"restart": restart, "coeffs": cf, "T": T,
                                           "ncycle": ncycle, "fps": fps, "gz": gz, "rho": rho,
                                           "selfgrav": selfgrav, "tc": tc,
                                           "tspeed": min(T, 5.0)},
                           "log.shake")
        nl, ns = counts(conc, self.args.counts)
        row = dict(run=name, study=study, conc=conc, c_small=TABLE2[conc][0], seed=prep_seed,
                   counts=self.args.counts, nlarge=nl, nsmall=ns,
                   en=coeffs[0], et=coeffs[1], wall_en=coeffs[2], wall_et=coeffs[3],
                   ncycle=ncycle, steps_per_fall=round(math.sqrt(2 * 0.003 / G0) * 125 * ncycle),
                   fps=fps, g=gz / G0, rho=rho, tc=tc, T=T, wall_s=round(wall, 1), ranks=self.args.np)
        row.update(self.analyse(d, fps))
        run_maps(d, row)
        speed_trace_plot(d, row)
        if not self.args.keep_traj:
            for f in (TRAJ, "tracer.dump"):
                os.remove(os.path.join(d, f))
        return row

    def hs(self, d, outname, *args):
        with open(os.path.join(d, outname), "w") as f:
            r = subprocess.run([self.hsanalyse, *args], cwd=d, stdout=f, stderr=subprocess.PIPE,
                               text=True)
        if r.returncode != 0:
            sys.exit(f"hsanalyse {' '.join(args)} failed in {d}: {r.stderr}")

    def rstar(self, d, outname, lag, sk):
        """r* of the self van Hove function over lag frames (written to outname)."""
        self.hs(d, outname, "vanhove", TRAJ, "--plane", "z", "--lag", str(lag), *sk)
        return float(open(os.path.join(d, outname)).readline().split("r* = ")[1].split(")")[0])

    def strings(self, d, outname, lag, rstar, sk):
        """The strings over lag frames with mobility threshold rstar, per origin (a table)."""
        self.hs(d, outname, "strings", TRAJ, "--plane", "z", "--lag", str(lag), "--rstar",
                repr(rstar), *sk)
        return np.loadtxt(os.path.join(d, outname), ndmin=2)

    def analyse(self, d, fps):
        """Grain boundaries, MSD and cage breaking, van Hove r*, strings, speeds."""
        res = {}
        self.hs(d, "psi6.txt", "psi6", TRAJ)
        psi = np.loadtxt(os.path.join(d, "psi6.txt"), ndmin=2)
        # the paper measures the grain-boundary coverage about once per second
        every = max(1, int(round(fps)))
        gb = psi[::every, 3]
        res["gb_coverage_mean"] = float(np.mean(gb))
        res["gb_coverage_std"] = float(np.std(gb))
        res["gb_small_share"] = float(np.mean(psi[::every, 4]))
        res["psi6_mean"] = float(np.mean(psi[::every, 2]))
        nfr = psi.shape[0]
        self.hs(d, "psi6_first.txt", "psi6-atom", TRAJ, "--frame", "0")
        self.hs(d, "psi6_last.txt", "psi6-atom", TRAJ, "--frame", str(nfr - 1))
        # the bed against the paper's description (its crystals "all aligned", its small
        # particles in the grain boundaries, its coverage about constant): the alignment of the
        # crystalline particles (|psi6| >= 0.7), |sum psi6| / sum |psi6| (1: one orientation),
        # at the start and the end, and the change of the coverage over the run
        for tag, fname in (("start", "psi6_first.txt"), ("end", "psi6_last.txt")):
            pa = np.loadtxt(os.path.join(d, fname), ndmin=2)
            cr = pa[:, 1] >= 0.7
            if cr.any():
                res[f"alignment_{tag}"] = float(abs(np.sum(pa[cr, 2] + 1j * pa[cr, 3])) /
                                                np.sum(pa[cr, 1]))
        res["gb_coverage_change"] = float(gb[-1] - gb[0]) if len(gb) > 1 else 0.0
        # the start-up transient dropped before the all-origin averages (MSD, alpha2, van Hove,
        # strings): --transient seconds, at most a quarter of the run
        skip = int(round(min(self.args.transient, 0.25 * (nfr - 1) / fps) * fps))
        sk = ["--skip", str(skip)] if skip > 0 else []
        res["transient_s"] = skip / fps
        nfr -= skip
        self.hs(d, "msd.txt", "msd", TRAJ, "--plane", "z", "--lags", "all", *sk)
        msd = np.loadtxt(os.path.join(d, "msd.txt"), ndmin=2)
        dt_frame = 1.0 / fps
        lag = msd[:, 0]
        t = lag * dt_frame
        # t*: the peak of alpha2 among lags from tmin_star to a third of the run (the paper: the
        # cage-breaking time scale). Shorter lags are left out: the rattling of a sphere in its
        # cage over a few vibration cycles is strongly non-Gaussian too (alpha2 peaks at one
        # cycle), unrelated to cage breaking. The plateau: the smallest local log-log slope of
        # the MSD before t*.
        # t* only at a genuine interior maximum of alpha2 over the window (above its values at
        # both ends); otherwise no t* is taken (not the window's end) and the analyses at t*
        # (van Hove, strings) are left out, said as such
        lo = max(1, int(round(self.args.tmin_star * fps)))
        hi = max(lo + 1, nfr // 3)
        k = alpha2_peak(lag, msd[:, 4], lo, hi)
        tstar = None
        if k is not None:
            tstar = int(lag[k])
            res["tstar_s"] = float(t[k])
            res["alpha2_peak"] = float(msd[k, 4])
        else:
            res["tstar_s"] = float("nan")
            res["tstar_note"] = (f"no t*: alpha2 has no interior maximum between "
                                 f"{lo * dt_frame:g} and {hi * dt_frame:g} s")
            print(f"  {os.path.basename(d)}: {res['tstar_note']} (the van Hove function and the "
                  f"strings at t* are not computed)", flush=True)
        pos = lag > 0
        lt, lm = np.log(t[pos]), np.log(np.maximum(msd[pos, 2], 1e-300))
        slope = np.gradient(lm, lt) if len(lt) > 2 else np.zeros_like(lt)
        sm = np.convolve(slope, np.ones(5) / 5, mode="same") if len(slope) > 5 else slope
        upto = max(1, np.searchsorted(t[pos], 2 * t[k])) if tstar else len(sm)
        j = int(np.argmin(sm[:upto]))
        res["plateau_t_s"] = float(t[pos][j])
        res["plateau_slope"] = float(sm[j])
        res["msd_plateau_mm2"] = float(msd[pos][j, 2] * 1e6)
        i1 = np.argmin(abs(t - 1.0))
        res["msd_1s_mm2"] = float(msd[i1, 2] * 1e6)
        rstar = 0.0
        if tstar:
            rstar = self.rstar(d, "vanhove.txt", tstar, sk)
            res["rstar_mm"] = rstar * 1e3
        if rstar > 0:
            st = self.strings(d, "strings.txt", tstar, rstar, sk)
            self.hs(d, "strings_hist.txt", "strings", TRAJ, "--plane", "z", "--lag",
                    str(tstar), "--rstar", repr(rstar), "--histogram", "1", *sk)
            res["mobile_per_frame"] = float(np.mean(st[:, 2]))
            res["strings_per_frame"] = float(np.mean(st[:, 3]))
            res["strings_ge2_per_frame"] = float(np.mean(st[:, 4]))
            res["strings_ge2_sem"] = float(np.std(st[:, 4]) / math.sqrt(len(st)))
            res["string_len_number"] = float(np.mean(st[:, 5]))
            # with singletons (the Berardi analysis) and without
            w = st[:, 4] > 0
            res["string_len_ge2"] = float(np.average(st[w, 7], weights=st[w, 4])) if w.any() \
                else 0.0
            res["string_len_weight"] = float(np.mean(st[:, 6]))
        # the strings at one common lag for every run (whatever t*), with r* of the van Hove
        # function at that lag: with single mobile particles and without
        lc = int(round(self.args.string_lag * fps))
        if 1 <= lc < nfr:
            rc = self.rstar(d, "vanhove_common.txt", lc, sk)
            res["rstar_common_mm"] = rc * 1e3
            if rc > 0:
                st = self.strings(d, "strings_common.txt", lc, rc, sk)
                w = st[:, 4] > 0
                res["strings_common_all"] = float(np.mean(st[:, 3]))
                res["strings_common_ge2"] = float(np.mean(st[:, 4]))
                res["string_len_common_all"] = float(np.mean(st[:, 5]))
                res["string_len_common_ge2"] = float(np.average(st[w, 7], weights=st[w, 4])) \
                    if w.any() else 0.0
        res.update(self.speeds(d))
        # the density at which the gravitational energy of two touching large spheres,
        # G m^2 / d with m = rho pi d^3 / 6, equals their kinetic energy m v^2 / 2 at the mean
        # speed v measured (tracers, method A): rho = 3 v^2 / (pi G d^2) (the paper: 1.5e13)
        if "speed_A_mean_mm_s" in res:
            v = res["speed_A_mean_mm_s"] * 1e-3
            res["rho_balance"] = 3.0 * v * v / (math.pi * G_NEWTON * 0.003 ** 2)
        log = open(os.path.join(d, "log.shake")).read()
        for line in log.splitlines():
            if line.startswith("SHAKE:"):
                f = [int(float(p.split()[0])) for p in line.split(",")[1:7]]
                # the guards act on pair collisions and on contacts with every wall
                res.update(collisions=f[0], plate_contacts=f[1], elastic_tc=f[2],
                           elastic_vmin=f[3], elastic_maxevents=f[4], wall_contacts=f[5],
                           elastic_tc_share=f[2] / max(1, f[0] + f[5]))
        return res

    def speeds(self, d):
        """Mean horizontal speed of tracer spheres by the four methods of the paper's Table 4:
        A instantaneous, B 1250 fps, C 125 fps, D 125 fps smoothed over 0.1 s."""
        fr = read_dump(os.path.join(d, "tracer.dump"))
        steps = np.array([f[0] for f in fr])
        if len(steps) < 2:
            return {}
        data = np.array([f[1] for f in fr])  # frame, atom, column
        cols = fr[0][2]
        x, y = data[:, :, cols.index("x")], data[:, :, cols.index("y")]
        vx, vy = data[:, :, cols.index("vx")], data[:, :, cols.index("vy")]
        step_dt = self.step_dt(d)
        out = {}
        inst = np.hypot(vx, vy)
        per = {"A": inst.mean(axis=0)}
        for key, rate in (("B", 1250), ("C", 125)):
            n = int(round(1.0 / (rate * step_dt)))
            xs, ys = x[::n], y[::n]
            per[key] = (np.hypot(np.diff(xs, axis=0), np.diff(ys, axis=0)) * rate).mean(axis=0)
        n = int(round(1.0 / (125 * step_dt)))
        xs, ys = x[::n], y[::n]
        w = int(round(0.1 * 125))
        if len(xs) > 2 * w:
            ker = np.ones(w) / w
            xsm = np.array([np.convolve(xs[:, a], ker, mode="valid") for a in range(xs.shape[1])]).T
            ysm = np.array([np.convolve(ys[:, a], ker, mode="valid") for a in range(ys.shape[1])]).T
            per["D"] = (np.hypot(np.diff(xsm, axis=0), np.diff(ysm, axis=0)) * 125).mean(axis=0)
        # Fig. 7: one particle's horizontal speed over 0.25 s (from 1 s on, or the start),
        # instantaneous, from positions at 125 fps, and from those smoothed over 0.1 s
        t = (steps - steps[0]) * step_dt
        t0 = 1.0 if t[-1] >= 1.25 else 0.0
        sel = (t >= t0) & (t <= t0 + 0.25)
        with open(os.path.join(d, "speed_trace.txt"), "w") as f:
            f.write("# Fig. 7: tracer 1's horizontal speed (mm/s) against time (s)\n"
                    "# method time speed (A: instantaneous, C: 125 fps, D: 125 fps smoothed "
                    "over 0.1 s)\n")
            for tt, v in zip(t[sel], inst[sel, 0]):
                f.write(f"A {tt:.6g} {v * 1e3:.6g}\n")
            tc_ = t[::n]
            vc = np.hypot(np.diff(xs[:, 0]), np.diff(ys[:, 0])) * 125
            for tt, v in zip(tc_[1:] - 0.5 / 125.0, vc):    # between the two frames
                if t0 <= tt <= t0 + 0.25:
                    f.write(f"C {tt:.6g} {v * 1e3:.6g}\n")
            if "D" in per:
                vd = np.hypot(np.diff(xsm[:, 0]), np.diff(ysm[:, 0])) * 125
                td = tc_[:len(vd)] + 0.5 * w / 125.0    # between two windows' centres
                for tt, v in zip(td, vd):
                    if t0 <= tt <= t0 + 0.25:
                        f.write(f"D {tt:.6g} {v * 1e3:.6g}\n")
        for key, v in per.items():
            out[f"speed_{key}_one_mm_s"] = float(v[0] * 1e3)
            out[f"speed_{key}_mean_mm_s"] = float(v.mean() * 1e3)
            if len(v) > 1:
                # the spread among the tracers: what one particle's value (the paper's) may be
                # off by, and the standard error of their mean
                out[f"speed_{key}_sd_mm_s"] = float(np.std(v, ddof=1) * 1e3)
                out[f"speed_{key}_tracer_se_mm_s"] = float(np.std(v, ddof=1) / math.sqrt(len(v))
                                                           * 1e3)
        return out

    def step_dt(self, d):
        dt = None
        for line in open(os.path.join(d, "log.shake")):
            w = line.split()
            if len(w) == 2 and w[0] == "timestep":
                try:
                    dt = float(w[1])
                except ValueError:
                    pass
        if dt is None:
            raise RuntimeError("no time step in log.shake")
        return dt

    def write_summary(self):
        keys = []
        for r in self.rows:
            keys += [k for k in r if k not in keys]
        with open(os.path.join(self.out, "summary.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            for r in self.rows:
                w.writerow(r)


def binary_frames(path, which):
    """Frames number 'which' (indices, negative from the end) of a LAMMPS binary dump (dump
    custom to a file ending in .bin, format revision 2), as read_dump gives them; the frames
    between are skipped, not read."""
    heads = []
    with open(path, "rb") as f:
        size = os.fstat(f.fileno()).st_size
        while f.tell() < size:
            start = f.tell()
            (marker,) = struct.unpack("<q", f.read(8))
            magic = f.read(-marker) if -64 < marker < 0 else b""
            if magic != b"DUMPCUSTOM":
                raise ValueError(f"{path}: not a LAMMPS binary dump (revision 2 or later)")
            endian, _rev, step, natoms, tri = struct.unpack("<iiqqi", f.read(28))
            if endian != 1 or tri != 0:
                raise ValueError(f"{path}: other byte order or a triclinic box")
            f.read(24 + 48)
            (nfield,) = struct.unpack("<i", f.read(4))
            (nu,) = struct.unpack("<i", f.read(4))
            f.read(nu)
            if f.read(1) != b"\0":
                f.read(8)
            (nc,) = struct.unpack("<i", f.read(4))
            cols = f.read(nc).decode().split()
            (nchunk,) = struct.unpack("<i", f.read(4))
            chunks = []
            for _ in range(nchunk):
                (nd,) = struct.unpack("<i", f.read(4))
                chunks.append((f.tell(), nd))
                f.seek(8 * nd, 1)
            heads.append((start, step, natoms, nfield, cols, chunks))
        out = []
        for k in which:
            _, step, natoms, nfield, cols, chunks = heads[k]
            vals = []
            for at, nd in chunks:
                f.seek(at)
                vals.append(np.frombuffer(f.read(8 * nd), dtype="<f8"))
            rows = np.concatenate(vals).reshape(natoms, nfield)
            out.append((step, rows[np.argsort(rows[:, 0])], cols))
    return out


def first_last_frames(path):
    """The first and the last frame of a LAMMPS dump (text, or binary: *.bin), as read_dump
    gives them, without parsing the frames between."""
    if path.endswith(".bin"):
        return binary_frames(path, [0, -1])
    first, last = [], []
    with open(path) as f:
        cur = None
        for line in f:
            if line.startswith("ITEM: TIMESTEP"):
                if cur is not None and not first:
                    first = cur
                cur = [line]
            else:
                cur.append(line)
        last = cur
    if not first:
        first = last

    def parse(lines):
        n = int(lines[3])
        cols = lines[8].split()[2:]
        rows = np.array([l.split() for l in lines[9:9 + n]], dtype=float)
        return int(lines[1]), rows[np.argsort(rows[:, 0])], cols

    return [parse(first), parse(last)]


def read_dump(path):
    """Frames of a LAMMPS text dump: (step, rows sorted by id, column names)."""
    frames = []
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        step = int(lines[i + 1])
        n = int(lines[i + 3])
        cols = lines[i + 8].split()[2:]
        rows = np.array([l.split() for l in lines[i + 9:i + 9 + n]], dtype=float)
        rows = rows[np.argsort(rows[:, 0])]
        frames.append((step, rows, cols))
        i += 9 + n
    return frames


# ---------------------------------------------------------------------------------------------
# summary and plots

PAPER = {
    "Table 4 speeds (mm/s)": "A 9.9, B 8.5, C 4.4, D 2.0",
    "Fig. 6": "grain-boundary coverage rises with small-particle concentration",
    "Figs. 9-10": "strings grow in number and length with concentration",
    "Fig. 11": "strings shrink in number and length as external gravity rises",
}


def claims(rows):
    """The paper's qualitative claims, checked on the runs at hand (None: not run)."""
    out = []
    base = sorted([r for r in rows if r["study"] == "baseline"], key=lambda r: r["conc"])

    def trend(rs, key, x, sign):
        if len(rs) < 2:
            return None, "not run"
        if any(key not in r for r in rs):
            nostar = [r["run"] for r in rs if key not in r and "tstar_note" in r]
            if nostar:
                return None, "not resolved: no t* (alpha2 has no interior maximum) in " + \
                    ", ".join(nostar)
            return None, "not run"
        v = [r[key] for r in rs]
        se = [r.get(key + "_se", 0.0) for r in rs]
        vals = ", ".join(f"{r[x]:g}: {r[key]:.3g}" + (
            f" +- {r[key + '_se']:.2g}" if math.isfinite(r.get(key + "_se", float("nan")))
            else "") for r in rs)
        # with replicas, decided only where the difference of the ends exceeds twice their
        # combined standard error (not where an end has a single value: its error is unknown)
        if any(r.get("replicas", 1) > 1 for r in rs):
            if not all(math.isfinite(e) for e in (se[0], se[-1])):
                return None, "not resolved (an end has one replica's value only): " + vals
            if abs(v[-1] - v[0]) <= 2 * math.hypot(se[0], se[-1]):
                return None, "not resolved (within twice the combined standard error): " + vals
        ok = sign * (v[-1] - v[0]) > 0
        return ok, vals

    for key, what in (("gb_coverage_mean", "grain-boundary coverage rises with concentration"),
                      ("strings_ge2_per_frame", "strings (2 or more) per frame rise with "
                                                "concentration"),
                      ("string_len_ge2", "mean string length (2 or more) rises with "
                                         "concentration"),
                      ("strings_common_ge2", "strings (2 or more) per frame at the common lag "
                                             "rise with concentration"),
                      ("string_len_common_ge2", "mean string length (2 or more) at the common "
                                                "lag rises with concentration")):
        ok, vals = trend(base, key, "conc", +1)
        out.append((what, ok, vals))
    grav = sorted([r for r in rows if r["study"] == "gravity"], key=lambda r: r["g"])
    for key, what in (("strings_ge2_per_frame", "strings per frame fall as external gravity "
                                                "rises"),
                      ("string_len_ge2", "mean string length falls as external gravity rises")):
        ok, vals = trend(grav, key, "g", -1)
        out.append((what, ok, vals))
    sp = [r for r in rows if "speed_D_mean_mm_s" in r]
    if sp:
        r = sp[0]
        v = [r[f"speed_{k}_mean_mm_s"] for k in "ABCD"]
        out.append(("the sampled speed falls with the frame interval and smoothing (A > B > C > "
                    "D, Table 4)", v[0] > v[1] > v[2] > v[3],
                    ", ".join(f"{k} {x:.2f}" for k, x in zip("ABCD", v)) + " mm/s"))
    return out


def write_markdown(out, rows):
    keys = ["run", "conc", "nlarge", "nsmall", "T", "en", "et", "wall_en", "wall_et", "steps_per_fall", "g", "rho",
            "tc", "elastic_tc_share", "gb_coverage_mean", "gb_coverage_std",
            "gb_coverage_change", "gb_small_share", "alignment_start", "alignment_end",
            "transient_s",
            "tstar_s", "rstar_mm", "strings_ge2_per_frame", "string_len_ge2", "string_len_number",
            "strings_common_ge2", "strings_common_all", "string_len_common_ge2",
            "string_len_common_all", "msd_1s_mm2", "rho_balance", "collisions", "wall_s"]
    lines = ["# Shaken bidisperse monolayer (Murdoch et al. 2012): summary", "",
             "Every run of this study; all numbers from hsanalyse on the run's trajectory "
             "(grain boundaries: |psi6| < 0.7, sampled once per second; t*: interior maximum of alpha2, nan where it has none (then no van Hove function or strings); r*: "
             "last crossing of the van Hove function with its Gaussian; strings of 2 or more "
             "mobile particles, delta = 0.6 large diameters). Columns: concentration (% of the "
             "covered area), numbers of large and small spheres (--counts), shaking time (s), restitution, steps to fall one diameter, "
             "gravity (g), density (kg/m^3), TC time (s) and share of the pair collisions and wall contacts it made elastic, "
             "grain-boundary coverage (mean, std over time, change from the first to the last "
             "second), the share of the small particles in grain boundaries, the alignment of "
             "the crystalline particles |sum psi6| / sum |psi6| at the start and the end (1: "
             "one orientation, as the paper's crystals), the start-up transient dropped "
             "before the all-origin averages (s), t* "
             "(s), r* (mm), strings per frame, mean string length (2 or more; with single "
             "mobile particles), the same at one common lag for every run (--string-lag: "
             "strings of 2 or more, all strings, their mean lengths), MSD at 1 s (mm^2), "
             "the density (kg/m^3) at which the gravitational energy of two touching large "
             "spheres equals their kinetic energy at the measured mean speed (3 v^2 / (pi G "
             "d^2); the paper: 1.5e13), collisions, wall-clock time (s).", "",
             "| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    for r in rows:
        cells = []
        for k in keys:
            v = r.get(k, "")
            cell = f"{v:.4g}" if isinstance(v, float) else str(v)
            if k + "_se" in r and math.isfinite(r[k + "_se"]):
                cell += f" +- {r[k + '_se']:.2g}"
            if k + "_n" in r:
                cell += f" ({r[k + '_n']} of {r.get('replicas', 1)})"
            cells.append(cell)
        lines.append("| " + " | ".join(cells) + " |")
    sp = [r for r in rows if "speed_A_mean_mm_s" in r]
    if sp:
        lines += ["", "## Mean horizontal speed by four methods (Table 4)", "",
                  "Tracer spheres over the first 5 s (or the run): A instantaneous, B 1250 fps, "
                  "C 125 fps, D 125 fps with positions smoothed over 0.1 s. The paper's one "
                  "particle: " + PAPER["Table 4 speeds (mm/s)"] + ". Uncertainties: for one "
                  "particle the standard deviation among the tracers (what a single particle's "
                  "value may be off by), for the tracer mean its standard error (over the "
                  "tracers, or over the replicas where there are several).", "",
                  "| run | one particle A, B, C, D (mm/s) | tracer mean A, B, C, D (mm/s) |",
                  "|---|---|---|"]

        def pm(r, k, kind, err):
            v = r.get(f"speed_{k}_{kind}_mm_s", float("nan"))
            e = r.get(f"speed_{k}_{kind}_mm_s_se") if kind == "mean" else None
            e = e if e is not None and math.isfinite(e) else r.get(f"speed_{k}_{err}_mm_s")
            return f"{v:.2f}" + (f" +- {e:.2f}" if e is not None and math.isfinite(e) else "")
        for r in sp:
            one = ", ".join(pm(r, k, "one", "sd") for k in "ABCD")
            mean = ", ".join(pm(r, k, "mean", "tracer_se") for k in "ABCD")
            lines.append(f"| {r['run']} | {one} | {mean} |")
    lines += ["", "## The paper's qualitative claims", "", "| claim | holds | values |",
              "|---|---|---|"]
    for what, ok, vals in claims(rows):
        held = ('not resolved' if vals.startswith('not resolved') else 'not run') if ok is None \
            else ('yes' if ok else 'NO')
        lines.append(f"| {what} | {held} | "
                     f"{vals} |")
    open(os.path.join(out, "summary.md"), "w").write("\n".join(lines) + "\n")
    with open(os.path.join(out, "claims.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["claim", "holds", "values"])
        for what, ok, vals in claims(rows):
            w.writerow([what, "" if ok is None else int(ok), vals])


def speed_trace_plot(d, r):
    """Fig. 7: one particle's horizontal speed by three methods over 0.25 s."""
    path = os.path.join(d, "speed_trace.txt")
    if not os.path.exists(path):
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    fig, a = plt.subplots(figsize=(7, 4.2))
    style = {"A": ("-", "instantaneous (simulation output)"),
             "C": ("ko", "from positions at 125 fps"),
             "D": ("o", "125 fps, positions smoothed over 0.1 s")}
    for m, (fmt, label) in style.items():
        pts = np.array([[float(w[1]), float(w[2])] for w in rows if w[0] == m])
        if len(pts):
            kw = dict(mfc="none") if m == "D" else {}
            a.plot(pts[:, 0], pts[:, 1], fmt, ms=4, lw=0.8, label=label, **kw)
    a.set_xlabel("time since the start of shaking (s)")
    a.set_ylabel("horizontal speed of one particle (mm/s)")
    a.set_title(f"one particle's speed by three methods (cf. Fig. 7), {r['run']}", fontsize=10)
    a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "speed_trace.png"), dpi=300)
    plt.close(fig)


def run_maps(d, r):
    """|psi6| maps of the first and the last frame of one run (Figs. 3 to 5)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    fr = first_last_frames(os.path.join(d, TRAJ))
    fig, ax = plt.subplots(1, 2, figsize=(12, 5.6))
    for a, (k, title, fname) in zip(ax, ((0, "start of shaking (cf. Fig. 4)", "psi6_first.txt"),
                                        (-1, "end of the run (cf. Figs. 3, 5)",
                                         "psi6_last.txt"))):
        step, rows_, cols = fr[k]
        psi = np.loadtxt(os.path.join(d, fname), ndmin=2)
        p = dict(zip(psi[:, 0].astype(int), psi[:, 1]))
        x, y = rows_[:, cols.index("x")] * 1e3, rows_[:, cols.index("y")] * 1e3
        typ = rows_[:, cols.index("type")]
        c = np.array([p[int(i)] for i in rows_[:, 0]])
        # the spheres drawn to scale: circles of their radii (1.5 and 1 mm)
        rad = np.where(typ == 1, 1.5, 1.0)
        sc = PatchCollection([Circle((u, w), q) for u, w, q in zip(x, y, rad)], cmap="gray_r",
                             linewidths=0.0)
        sc.set_array(c)
        sc.set_clim(0, 1)
        a.add_collection(sc)
        sm = typ == 2
        a.add_collection(PatchCollection([Circle((u, w), 1.0) for u, w in zip(x[sm], y[sm])],
                                         facecolors="none", edgecolors="red", linewidths=0.5))
        a.plot([], [], "o", mfc="none", mec="red", label="small spheres (2 mm)")
        a.set_xlim(x.min() - 2, x.max() + 2)
        a.set_ylim(y.min() - 2, y.max() + 2)
        a.set_aspect("equal")
        a.set_xlabel("x (mm)")
        a.set_ylabel("y (mm)")
        a.set_title(f"bond-orientational order |psi6|, {title}\n({r['run']})", fontsize=10)
        a.legend(loc="upper right", fontsize=7)
    fig.colorbar(sc, ax=ax, shrink=0.8, label="|psi6| (grain boundary: < 0.7)")
    fig.savefig(os.path.join(d, "psi6_maps.png"), dpi=300)
    plt.close(fig)


def plots(out, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt


    base = sorted([r for r in rows if r["study"] == "baseline"], key=lambda r: r["conc"])
    if base:
        fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
        c = [r["c_small"] for r in base]
        ax[0].errorbar(c, [100 * r["gb_coverage_mean"] for r in base],
                       yerr=[100 * r["gb_coverage_std"] for r in base], fmt="o-")
        ax[0].set_xlabel("small-particle concentration (% of covered area)")
        ax[0].set_ylabel("grain-boundary coverage (%)")
        ax[0].set_title("grain-boundary coverage against concentration (cf. Fig. 6)\n"
                        "error bars: std over time", fontsize=9)
        ax[1].errorbar(c, [r.get("strings_ge2_per_frame", np.nan) for r in base],
                       yerr=[r.get("strings_ge2_sem", 0) for r in base], fmt="o-",
                       label="at t* (none: no interior maximum of alpha2)")
        ax[1].plot(c, [r.get("strings_common_ge2", np.nan) for r in base], "s--",
                   label="at the common lag (--string-lag)")
        ax[1].legend(fontsize=7)
        ax[1].set_xlabel("small-particle concentration (% of covered area)")
        ax[1].set_ylabel("strings (>= 2 particles) per frame")
        ax[1].set_title("strings per frame against concentration (cf. Fig. 9)\n"
                        "error bars: standard error over frames", fontsize=9)
        ax[2].plot(c, [r.get("string_len_ge2", np.nan) for r in base], "o-", label=">= 2")
        ax[2].plot(c, [r.get("string_len_number", np.nan) for r in base], "s--",
                   label="with single particles")
        ax[2].set_xlabel("small-particle concentration (% of covered area)")
        ax[2].set_ylabel("mean string length (particles)")
        ax[2].set_title("mean string length against concentration (cf. Fig. 10)", fontsize=9)
        ax[2].legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, "concentration.png"), dpi=300)
        plt.close(fig)

    def is_case(r, case):
        return r["study"] == "restitution" and (r["en"], r["et"], r["wall_en"], r["wall_et"]) \
            == case

    for fname, pick, title in (
            ("msd.png", lambda r: r["study"] == "baseline" or is_case(r, CASE_A) or
             is_case(r, CASE_B), "baseline and the extreme cases A and B (Fig. 8)"),
            ("msd_restitution.png", lambda r: r["study"] == "restitution",
             "the restitution sets of Table 5")):
        sel = [r for r in rows if pick(r)]
        if not sel:
            continue
        fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
        for r in sel:
            m = np.loadtxt(os.path.join(out, r.get("run_dirs", [r["run"]])[0], "msd.txt"),
                           ndmin=2)
            m = m[(m[:, 0] > 0) & (m[:, 0] <= len(m) / 3)]  # longer lags have few origins
            t = m[:, 0] / r["fps"]
            tag = " (case A)" if is_case(r, CASE_A) else " (case B)" if is_case(r, CASE_B) else ""
            label = (f"{r['run']}{tag}: e_n {r['en']}, e_t {r['et']}, walls {r['wall_en']}, "
                     f"{r['wall_et']}")
            ax[0].loglog(t, m[:, 2] * 1e6, label=label)
            ax[1].semilogx(t, m[:, 4], label=r["run"])
        ax[0].set_xlabel("lag time (s)")
        ax[0].set_ylabel("mean-squared displacement (mm^2)")
        ax[0].set_title("MSD over all time origins: " + title, fontsize=9)
        ax[0].legend(fontsize=6)
        ax[1].set_xlabel("lag time (s)")
        ax[1].set_ylabel("non-Gaussian parameter alpha2 (2d)")
        ax[1].set_title("non-Gaussian parameter: its interior maximum is t*", fontsize=9)
        ax[1].legend(fontsize=6)
        fig.tight_layout()
        fig.savefig(os.path.join(out, fname), dpi=300)
        plt.close(fig)

    for study, key, label, fname in (("gravity", "g", "external gravity (g)", "gravity.png"),
                                     ("selfgravity", "rho", "particle density (kg/m^3)",
                                      "density.png")):
        rs = sorted([r for r in rows if r["study"] == study], key=lambda r: r[key])
        if not rs:
            continue
        fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
        x = [r[key] for r in rs]
        ax[0].errorbar(x, [r.get("strings_ge2_per_frame", np.nan) for r in rs],
                       yerr=[r.get("strings_ge2_sem", 0) for r in rs], fmt="o-")
        ax[1].plot(x, [r.get("string_len_ge2", np.nan) for r in rs], "o-")
        for a in ax:
            a.set_xscale("log")
            a.set_xlabel(label)
        ax[0].set_ylabel("strings (>= 2 particles) per frame")
        ax[1].set_ylabel("mean string length (particles)")
        fig.suptitle(("strings against external gravity (cf. Fig. 11)" if study == "gravity"
                      else "strings against particle density, self-gravity (cf. Fig. 12)") +
                     "; error bars: standard error over frames", fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(out, fname), dpi=300)
        plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--full", action="store_true", help="the paper's study: 40 s per run, "
                    "every concentration and sweep")
    ap.add_argument("--study", nargs="*", default=None,
                    choices=["baseline", "restitution", "timestep", "sampling", "tc",
                             "gravity", "selfgravity"])
    ap.add_argument("--conc", nargs="*", type=int, default=None, choices=sorted(TABLE2))
    ap.add_argument("--T", type=float, default=None, help="seconds of shaking per run")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks per LAMMPS run")
    ap.add_argument("--jobs", type=int, default=None,
                    help="runs at the same time (default: cores / ranks per run)")
    ap.add_argument("--seed", type=int, default=2012)
    ap.add_argument("--counts", choices=["coverage", "table2"], default="coverage",
                    help="the numbers of spheres: from the paper's coverages (default) or its "
                    "Table 2 counts (19 more, about 85 %% coverage); the paper gives both")
    ap.add_argument("--replicas", type=int, default=None,
                    help="preparations per point from the seeds seed, seed+1, ... (default 1, "
                    "3 with --full): summary.md and the plots give mean +- standard error, and "
                    "a claim is decided only where the difference exceeds twice the combined "
                    "standard error")
    ap.add_argument("--keep-traj", type=int, default=None,
                    help="1: keep each run's trajectories (about 8 MB per second of shaking); "
                    "default 1 for the short default run, 0 with --full")
    ap.add_argument("--transient", type=float, default=5.0,
                    help="seconds of shaking dropped before the all-origin averages (MSD, "
                    "alpha2, van Hove, strings), at most a quarter of the run (default 5: the "
                    "MSD at 1 s from origins in the first seconds is 2 to 5 times its later "
                    "value, doc/seed_study.md)")
    ap.add_argument("--string-lag", type=float, default=1.0,
                    help="the common lag (s) at which every run's strings are also reported")
    ap.add_argument("--tmin-star", type=float, default=0.25,
                    help="shortest lag (s) searched for the alpha2 peak t*")
    ap.add_argument("--out", default=os.path.join(HERE, "out"))
    args = ap.parse_args()
    if args.jobs is None:
        args.jobs = max(1, (os.cpu_count() or 1) // args.np)
    if args.T is None:
        args.T = 40.0 if args.full else 4.0
    if args.keep_traj is None:
        args.keep_traj = 0 if args.full else 1
    if args.replicas is None:
        args.replicas = 3 if args.full else 1
    if args.replicas < 1:
        sys.exit("study.py: --replicas must be >= 1")
    studies = args.study if args.study is not None else (
        ["baseline", "restitution", "timestep", "sampling", "tc", "gravity", "selfgravity"]
        if args.full
        else ["baseline"])
    concs = args.conc or ([3, 5, 7, 10] if args.full else [3, 10])
    R = Runner(args)
    specs = []
    for study in studies:
        if study == "baseline":
            specs += [dict(name=f"baseline_c{c:02d}", conc=c) for c in concs]
        elif study == "restitution":
            specs += [dict(name=f"restitution_{k:02d}", coeffs=(en, et, wen, wet), study=study)
                      for k, (_, en, et, wen, wet) in enumerate(TABLE5[1:], start=1)]
        elif study == "timestep":
            # Table 5: the series with (0.8, 0.9, 0.6, 0.95), its 130 steps per fall included
            specs += [dict(name=f"timestep_{n}", ncycle=n, coeffs=TIMESTEP_COEFFS, study=study)
                      for n in NCYCLES]
        elif study == "sampling":
            specs += [dict(name=f"sampling_{f:.0f}fps", fps=f, study=study) for f in FPS[1:]]
        elif study == "tc":
            specs += [dict(name=f"tc_{tc:g}", tc=tc, study=study) for tc in TCS]
        elif study == "gravity":
            specs += [dict(name=f"gravity_{g:g}g", gz=g * G0, study=study) for g in GRAVITIES]
        elif study == "selfgravity":
            specs += [dict(name=f"selfgravity_{rho:.0e}", gz=0.0, rho=rho, selfgrav=1,
                           study=study) for rho in DENSITIES]
    # replicas: each point prepared and shaken from args.seed, args.seed + 1, ...
    seeds = [args.seed + k for k in range(args.replicas)]
    runs = []
    for s_ in specs:
        for k, sd in enumerate(seeds):
            r = dict(s_, seed=sd)
            if args.replicas > 1:
                r["name"] = f"{s_['name']}_r{k + 1}"
            runs.append((s_["name"], r))
    print(f"seed study: {', '.join(studies)}: {len(specs)} points x {args.replicas} "
          f"replica(s) of {args.T} s of shaking, {args.jobs} at a time on {args.np} rank(s) "
          f"each; output in {R.out}", flush=True)
    # the prepared monolayers first (one per concentration and seed), then the runs
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        list(pool.map(lambda cs: R.prepare(*cs),
                      sorted({(r.get("conc", 10), r["seed"]) for _, r in runs})))
        for (point, _), row in zip(runs, pool.map(lambda pr: R.shake(**pr[1]), runs)):
            row["point"] = point
            R.rows.append(row)
            R.write_summary()
    points = aggregate(R.rows) if args.replicas > 1 else R.rows
    write_markdown(R.out, points)
    plots(R.out, points)
    print(open(os.path.join(R.out, "summary.md")).read())
    print(f"SEED: {len(R.rows)} runs in {R.clock().strip()}; summary in "
          f"{os.path.join(R.out, 'summary.md')}, plots in {R.out}", flush=True)


if __name__ == "__main__":
    main()
