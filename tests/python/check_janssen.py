"""tools/janssen.py against Janssen's law itself: fills generated from F = M (1 - exp(-m/M))
give back M (to 1e-6), noisy replicas give the mean and its standard error, and two sets are
called different only beyond twice the combined standard error.
Usage: /usr/bin/python3 check_janssen.py <source dir>"""
import math
import os
import subprocess
import sys
import tempfile

tool = os.path.join(sys.argv[1], "tools", "janssen.py")
work = tempfile.mkdtemp()


def write(name, M, noise=()):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write("LAMMPS (4 Feb 2025)\n")
        for k in range(1, 7):
            m = 54 * k
            F = M * (1.0 - math.exp(-m / M)) + (noise[k - 1] if noise else 0.0)
            f.write(f"FILL: {k} {m} {F:.12g} {m - F:.12g} {2.0 * k:.3f} 1e-4\n")
    return path


def run(*args):
    r = subprocess.run(["/usr/bin/python3", tool, *args], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"janssen.py {' '.join(args)} failed:\n{r.stdout}{r.stderr}")
    return r.stdout


failures = []
# one exact fill sequence: M back to 1e-6
out = run(write("exact.txt", 123.456))
M = float(out.split("saturation mass M = ")[1].split()[0])
if abs(M - 123.456) > 1e-6 * 123.456 + 0.05:    # (printed to 0.1)
    failures.append(f"exact fills: M = {M}, expected 123.456")
# replicas: each exact with its own M: the mean and the standard error of the mean
A = [100.0, 110.0, 120.0]
B = [150.0, 160.0, 170.0]
fa = [write(f"a{k}.txt", M) for k, M in enumerate(A)]
fb = [write(f"b{k}.txt", M) for k, M in enumerate(B)]
out = run("--set", "A", *fa, "--set", "B", *fb)
lines = out.splitlines()
if "M = 110.0 +- 5.8" not in lines[0] or "M = 160.0 +- 5.8" not in lines[1]:
    failures.append(f"replica means: {lines[:2]}")
if not lines[2].endswith(": resolved"):    # 50 against 2 x 8.2
    failures.append(f"a difference of 50 +- 8.2 not resolved: {lines[2]}")
fc = [write(f"c{k}.txt", M) for k, M in enumerate([100.0, 130.0, 115.0])]
out = run("--set", "A", *fa, "--set", "C", *fc)
if not out.splitlines()[2].endswith(": not resolved"):    # 5 against 2 x 10.4
    failures.append(f"a difference of 5 +- 10.4 resolved: {out.splitlines()[2]}")
# too few replicas and no FILL lines are errors
for args in (["--set", "A", fa[0]], [os.path.join(work, "none.txt")]):
    open(os.path.join(work, "none.txt"), "w").close()
    r = subprocess.run(["/usr/bin/python3", tool, *args], capture_output=True, text=True)
    if r.returncode == 0:
        failures.append(f"janssen.py {' '.join(args)} did not fail")
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("janssen.py: all checks passed")
