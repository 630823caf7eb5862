#!/usr/bin/env bash
# Run tests/analyser/in.identical with LAMMPS, then hsanalyse on its dump, and require the
# same psi6 (last frame) and the same MSD table; the same trajectory dumped in LAMMPS's binary
# format must give hsanalyse the same output to the last digit, and a truncated one an error. Usage: check_identical.sh <lmp> <plugin> <hsanalyse> <srcdir>
set -euo pipefail
lmp=$1 plugin=$2 ana=$3 src=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$lmp" -in "$src/in.identical" -log none -var hsplugin "$plugin" > out.txt 2>&1 || { cat out.txt; exit 1; }
read -r _ lmean lgb lngb < <(grep '^PSI6:' out.txt)
"$ana" psi6 traj.dump > psi6.txt
read -r _ _ amean agb _ angb < <(tail -n 1 psi6.txt)
echo "LAMMPS psi6: mean $lmean gb $lgb n_gb $lngb; hsanalyse: mean $amean gb $agb n_gb $angb"
[ "$lmean" = "$amean" ] && [ "$lgb" = "$agb" ] && [ "$lngb" = "$angb" ] || { echo "psi6 differs"; exit 1; }
# strings over the last 10 samples (fix strings) against the last origin of hsanalyse
read -r _ l1 l2 l3 l4 l5 l6 l7 < <(grep '^STRINGS:' out.txt)
"$ana" strings traj.dump --plane z --lag 20 --fraction 0.6 > strings.txt
read -r _ _ a1 a2 a3 a4 a5 a6 a7 < <(tail -n 1 strings.txt)
echo "LAMMPS strings: $l1 $l2 $l3 $l4 $l5 $l6 $l7; hsanalyse: $a1 $a2 $a3 $a4 $a5 $a6 $a7"
[ "$l1 $l2 $l3 $l4 $l5 $l6 $l7" = "$a1 $a2 $a3 $a4 $a5 $a6 $a7" ] || { echo "strings differ"; exit 1; }
"$ana" msd traj.dump --plane z --lags all > msd.txt
# compare msd, <dr^4>, alpha2 per lag (columns 3-5), relative 1e-12
paste <(grep -v '^#' msd.lammps.txt) <(grep -v '^#' msd.txt) | awk '
  function rel(a, b) { d = a - b; if (d < 0) d = -d; s = (a < 0 ? -a : a) + 1e-300; return d / s }
  { n++; for (c = 3; c <= 5; c++) if (rel($c, $(c + 5)) > 1e-12) { print "lag " $1 " column " c ": " $c " vs " $(c + 5); bad = 1 } }
  END { print n " lags compared"; if (n < 50 || bad) exit 1 }'
# the binary dump of the same frames: identical analyses (the text dump has %.17g, exact)
for cmd in "psi6" "strings|--plane z --lag 20 --fraction 0.6" "msd|--plane z --lags all"; do
  name=${cmd%%|*} opts=""
  [ "$name" != "$cmd" ] && opts=${cmd#*|}
  # shellcheck disable=SC2086
  "$ana" "$name" traj.dump $opts > text.txt
  # shellcheck disable=SC2086
  "$ana" "$name" traj.bin $opts > bin.txt
  cmp text.txt bin.txt || { echo "binary dump differs from text for: $name $opts"; exit 1; }
done
echo "binary dump: psi6, strings and msd identical to the text dump"
head -c $(( $(stat -c %s traj.bin) - 100 )) traj.bin > cut.bin
if "$ana" psi6 cut.bin > cut.txt 2>&1; then echo "a truncated binary dump was accepted"; exit 1; fi
grep -q "truncated" cut.txt || { echo "no 'truncated' in: $(cat cut.txt)"; exit 1; }
echo "truncated binary dump: $(head -n 1 cut.txt)"
