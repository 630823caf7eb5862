"""The LAMMPS Python module of the bootstrap's prefix drives the plugin (README, "Python").

Usage: PYTHONPATH=<prefix>/lib/python3/site-packages /usr/bin/python3 check_python_module.py
<plugin>. Two unit spheres meet head on at +-1 with e_n = 0.5: they separate at -+0.5, after
one collision; the collision count and the velocities are read back through the module."""
import sys

from lammps import lammps

plugin = sys.argv[1]
L = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
L.commands_string(f"""
plugin load {plugin}
units lj
atom_style sphere
atom_modify map array
boundary f f f
region b block -5 5 -5 5 -5 5
create_box 1 b
create_atoms 1 single -1 0 0
create_atoms 1 single 1 0 0
set group all diameter 1.0
set group all mass 1.0
velocity all set 0 0 0
set atom 1 vx 1.0
set atom 2 vx -1.0
pair_style hardsphere
pair_coeff 1 1 0.5 1.0
fix hs all nve/hardsphere
timestep 0.1
run 20
""")
ncoll = L.extract_fix("hs", 0, 1, 1)  # global vector element 2: collisions in all
L.command("variable v1 equal vx[1]")
L.command("variable v2 equal vx[2]")
v1, v2 = L.extract_variable("v1"), L.extract_variable("v2")
print(f"PYTHON: LAMMPS {L.version()}, {ncoll:g} collision(s), vx = {v1:g} {v2:g}")
ok = L.version() == 20250204 and ncoll == 1 and abs(v1 + 0.5) < 1e-12 and abs(v2 - 0.5) < 1e-12
L.close()
sys.exit(0 if ok else 1)
