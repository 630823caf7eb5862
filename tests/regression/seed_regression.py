#!/usr/bin/python3
"""Regression of the seed study's decks (examples/seed_monolayer): a 32 mm x 32 mm version of
the shaken monolayer (10 % small particles, 78 % coverage: a box this small jams at about
82 % under compression, where the square walls spoil the packing), prepared with in.prepare and
shaken with in.shake for 1 s, compared with reference thermo averages.

The shaking starts from a stored bed (seed_bed.data, written by in.prepare with seed 1 and
--write-bed), so that the comparison does not depend on the chaotic preparation; in.prepare
itself runs too and must give a bed in the final box without overlaps. The observables are time
averages over 1 s of shaking (collision and plate-contact rates, power dissipated in
collisions, kinetic energy, mean horizontal speed, grain-boundary coverage): one trajectory is chaotic, so its numbers change with any change
of round-off, but their averages do not. The tolerance of each is set from their spread over
runs whose initial velocities differ by 1e-12 (see --calibrate), and the test also shakes the
bed with the particles' e_n changed from 0.5 to 0.7, and with the walls' from 0.9 to 0.7, and
requires that each moves some observable out of tolerance: the comparison can fail.

Usage: seed_regression.py LMP PLUGIN [--calibrate N | --write-bed]
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from hslammps import thermo_rows  # noqa: E402
DECKS = os.path.join(ROOT, "examples", "seed_monolayer")
REF = os.path.join(HERE, "seed_shake.ref.json")
PREP = {"nlarge": 102, "nsmall": 25, "L0": 0.040, "L1": 0.032, "tmelt": 0.2, "tsettle": 0.2}
SHAKE = {"T": 1.0, "tspeed": 0.01, "ntracer": 1, "thermo_dt": 0.01, "L1": 0.032}
# physics changes that the comparison must see (each moves some observable out of tolerance)
PERTURBED = [("particle e_n 0.7 instead of 0.5", {"en": 0.7}),
             ("wall e_n 0.7 instead of 0.9", {"wen": 0.7})]
KEYS = ["collision_rate", "plate_rate", "dissipation", "ke", "vh", "gb"]


def run(lmp, plugin, deck, cwd, variables):
    cmd = [lmp, "-in", os.path.join(DECKS, deck), "-log", "log." + deck, "-screen", "none",
           "-var", "hsplugin", plugin]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    log = open(os.path.join(cwd, "log." + deck)).read()
    if r.returncode != 0 or any(l.startswith("ERROR") for l in log.splitlines()):
        sys.exit(f"{deck} failed:\n" + "\n".join(log.splitlines()[-6:]) + r.stderr)
    return log


def observables(log):
    """Time averages over the thermo rows of the shaking (after the first row)."""
    rows = thermo_rows(log)
    if len(rows) < 10:
        sys.exit("too few thermo rows in the shaking log")
    first, last = rows[0], rows[-1]
    body = rows[1:]
    mean = lambda k: sum(r[k] for r in body) / len(body)
    rate = lambda k: (last[k] - first[k]) / (last["Time"] - first["Time"])
    out = {"collision_rate": rate("f_hs[2]"), "plate_rate": rate("f_plates[2]"),
           "dissipation": rate("f_hs[7]"),
           "ke": mean("c_ke"), "vh": mean("c_vh"), "gb": mean("c_p[2]")}
    return out


BED_DECK = """plugin load {plugin}
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
read_data {data}
variable u atom 1+{eps}*sin(id*12.9898)
variable vx atom vx*v_u
variable vy atom vy*v_u
variable vz atom vz*v_u
velocity all set v_vx v_vy v_vz
pair_style hardsphere
pair_coeff * * 0.5 0.9
write_restart {out}
"""


def bed_restart(lmp, plugin, work, eps):
    """The stored bed as a restart file for in.shake, its velocities scaled by 1 + eps h(id)."""
    out = os.path.join(work, f"bed_{eps:g}.restart")
    if not os.path.exists(out):
        deck = os.path.join(work, "in.bed")
        open(deck, "w").write(BED_DECK.format(plugin=plugin, data=os.path.join(HERE, "seed_bed.data"),
                                              eps=repr(eps), out=out))
        r = subprocess.run([lmp, "-in", deck, "-log", "none", "-screen", "none"], cwd=work,
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit("could not make the bed restart: " + r.stdout + r.stderr)
    return out


def shake(lmp, plugin, work, eps=0.0, en=0.5, wen=0.9):
    d = os.path.join(work, f"shake_{eps:g}_{en}_{wen}")
    os.makedirs(d, exist_ok=True)
    cf = os.path.join(d, "coeffs.hardsphere")
    with open(cf, "w") as f:
        f.write(f"steel steel {en} 0.9\nsteel wall {wen} 0.9\n")
    log = run(lmp, plugin, "in.shake", d, dict(SHAKE, restart=bed_restart(lmp, plugin, work, eps),
                                                coeffs=cf))
    return observables(log)


def prepare(lmp, plugin, work, seed=1):
    """in.prepare on the small bed; returns the final state (id type radius x y z vx vy vz wx wy
    wz rows) and the log."""
    out = os.path.join(work, "prepared.restart")
    log = run(lmp, plugin, "in.prepare", work,
              dict(PREP, seed=seed, out=out,
                   coeffs=os.path.join(ROOT, "potentials", "murdoch2012.hardsphere")))
    deck = os.path.join(work, "in.dump")
    open(deck, "w").write(f"plugin load {plugin}\nread_restart {out}\n"
                          f"write_data {os.path.join(work, 'bed.data')} nocoeff\n")
    r = subprocess.run([lmp, "-in", deck, "-log", "none", "-screen", "none"], cwd=work,
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("could not write the bed: " + r.stdout + r.stderr)
    return os.path.join(work, "bed.data"), log


def check_bed(data):
    """The prepared bed: every sphere inside the final box, between the plates, no overlaps."""
    lines = open(data).read().split("Atoms")[1].split("Velocities")[0].splitlines()
    atoms = [list(map(float, l.split()[:7])) for l in lines
             if l.strip() and not l.strip().startswith("#")]
    h = PREP["L1"] / 2
    worst_wall, worst_pair = 1e300, 1e300
    for a in atoms:
        r = a[2] / 2
        x, y, z = a[4], a[5], a[6]
        worst_wall = min(worst_wall, h - abs(x) - r, h - abs(y) - r, z - r, 0.0031 - z - r)
    for i in range(len(atoms)):
        for j in range(i):
            a, b = atoms[i], atoms[j]
            dist = math.dist(a[4:7], b[4:7])
            worst_pair = min(worst_pair, dist - a[2] / 2 - b[2] / 2)
    n = PREP["nlarge"] + PREP["nsmall"]
    print(f"prepared bed: {len(atoms)} spheres (expected {n}); smallest wall gap {worst_wall:.3g} m, "
          f"smallest pair gap {worst_pair:.3g} m")
    return len(atoms) == n and worst_wall > -1e-10 and worst_pair > -1e-10


def main():
    lmp, plugin = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as work:
        if "--write-bed" in sys.argv:
            data, _ = prepare(lmp, plugin, work)
            shutil.copy(data, os.path.join(HERE, "seed_bed.data"))
            print("wrote", os.path.join(HERE, "seed_bed.data"))
            return
        if "--calibrate" in sys.argv:
            n = int(sys.argv[sys.argv.index("--calibrate") + 1])
            obs = [shake(lmp, plugin, work, eps=1e-12 * k) for k in range(n)]
            pert = {name: shake(lmp, plugin, work, **kw) for name, kw in PERTURBED}
            ref = {}
            for k in KEYS:
                v = [o[k] for o in obs]
                m = sum(v) / len(v)
                sd = math.sqrt(sum((x - m) ** 2 for x in v) / max(1, len(v) - 1))
                # tolerance: 4 standard deviations of the spread, at least 2 %
                ref[k] = {"value": m, "tolerance": max(4 * sd, 0.02 * abs(m)), "runs": v}
                ref[k].update({name: p[k] for name, p in pert.items()})
            json.dump({"observables": ref}, open(REF, "w"), indent=1)
            print(json.dumps(ref, indent=1))
            return
        ref = json.load(open(REF))
        data, _ = prepare(lmp, plugin, work)
        ok = check_bed(data)
        obs = shake(lmp, plugin, work)
        for k in KEYS:
            r = ref["observables"][k]
            bad = abs(obs[k] - r["value"]) > r["tolerance"]
            ok &= not bad
            print(f"{k:15s} {obs[k]:.6g}  reference {r['value']:.6g} +- {r['tolerance']:.3g}"
                  f"{'  OUT OF TOLERANCE' if bad else ''}")
        for name, kw in PERTURBED:
            pert = shake(lmp, plugin, work, **kw)
            moved = [f"{k} {pert[k]:.4g}" for k in KEYS
                     if abs(pert[k] - ref["observables"][k]["value"]) >
                     ref["observables"][k]["tolerance"]]
            print(f"with {name}, out of tolerance: {', '.join(moved) or 'none'}")
            if not moved:
                print(f"the regression cannot see {name}: tolerances too wide")
                ok = False
        print("REGRESSION:", "passed" if ok else "FAILED")
        sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
