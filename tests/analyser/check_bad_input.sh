#!/usr/bin/env bash
# hsanalyse on bad input: each case must exit with status 2 and a message naming the argument
# or the line at fault (not run on, not print nan or a zero); and --skip/--frames select the
# frames they say. Usage: check_bad_input.sh <hsanalyse>
set -uo pipefail
ana=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
# a small good dump: 4 frames of 8 particles on a 2d lattice, moving slowly
frame() { # step natoms xlo xhi x-of-atom-3
  printf 'ITEM: TIMESTEP\n%s\nITEM: NUMBER OF ATOMS\n%s\nITEM: BOX BOUNDS pp pp pp\n%s %s\n0 4\n-1 1\nITEM: ATOMS id type x y z radius\n' "$1" "$2" "$3" "$4"
  for i in 1 2 3 4 5 6 7 8; do
    x=$(( (i - 1) % 4 )) y=$(( (i - 1) / 4 ))
    if [ "$i" = 3 ]; then echo "$i 1 $5 $y 0 0.5"; else echo "$i 1 $x.$1 $y 0 0.5"; fi
  done
}
{ frame 1 8 0 4 2.1; frame 2 8 0 4 2.2; frame 3 8 0 4 2.3; frame 4 8 0 4 2.4; } > good.dump
{ frame 1 8 0 4 2.1; frame 2 8 0 4 nan; frame 3 8 0 4 2.3; } > nan.dump
{ frame 1 8 4 0 2.1; frame 2 8 4 0 2.2; } > box.dump
{ frame 1 -5 0 4 2.1; } > negative.dump
{ frame 1 99999999999 0 4 2.1; } > huge.dump
{ frame 1 20 0 4 2.1; } > short.dump
fails=0
expect() { # pattern, then the command line
  local pattern=$1; shift
  out=$("$ana" "$@" 2>&1); rc=$?
  if [ $rc -ne 2 ] || ! grep -q -- "$pattern" <<< "$out"; then
    echo "FAIL: hsanalyse $* -> status $rc: $out (expected status 2 and: $pattern)"; fails=$((fails + 1))
  else
    echo "ok: hsanalyse $* -> $out"
  fi
}
"$ana" msd good.dump --plane z > /dev/null || { echo "FAIL: the good dump does not analyse"; exit 1; }
expect "line 29: an id, coordinate or radius is not a finite number" psi6 nan.dump
expect "line 29: an id, coordinate or radius is not a finite number" msd nan.dump
expect "box bounds xlo = 4, xhi = 0: lo must be less than hi" psi6 box.dump
expect "NUMBER OF ATOMS '-5' must be a whole number from 0 to 2147483647" msd negative.dump
expect "NUMBER OF ATOMS '99999999999' must be a whole number" msd huge.dump
expect "NUMBER OF ATOMS says 20, the file ends after 8 atom lines" msd short.dump
expect "strings take --rstar R or --fraction F, not both" strings good.dump --lag 1 --rstar 0.1 --fraction 0.5
expect "\-\-fraction 2 must be in (0, 1\]" strings good.dump --lag 1 --fraction 2
expect "\-\-rstar -1 must be > 0" strings good.dump --lag 1 --rstar -1
expect "\-\-threshold nan is not a finite number" psi6 good.dump --threshold nan
expect "\-\-threshold 0 must be in (0, 1\]" psi6 good.dump --threshold 0
expect "\-\-k abc is not a finite number" psi6 good.dump --k abc
expect "\-\-k 2.5 must be a whole number" psi6 good.dump --k 2.5
expect "\-\-bins 0 must be >= 1" vanhove good.dump --lag 1 --bins 0
expect "\-\-bins -3 must be >= 1" vanhove good.dump --lag 1 --bins -3
expect "\-\-lags x is not a finite number" msd good.dump --lags x
expect "\-\-delta -1 must be > 0" strings good.dump --lag 1 --fraction 0.5 --delta -1
expect "\-\-skip -1 must be >= 0 frames" msd good.dump --skip -1
expect "cannot skip 4 frames of 4" msd good.dump --skip 4
expect "\-\-frames 0 must be >= 1" msd good.dump --frames 0
# --skip and --frames select frames: the same analysis as a dump of those frames alone
{ frame 2 8 0 4 2.2; frame 3 8 0 4 2.3; } > window.dump
a=$("$ana" msd good.dump --plane z --lags all --skip 1 --frames 2 2>&1)
b=$("$ana" msd window.dump --plane z --lags all 2>&1)
if [ "$a" != "$b" ]; then
  echo "FAIL: --skip 1 --frames 2 differs from the window's own dump:"; echo "$a"; echo "$b"
  fails=$((fails + 1))
fi
[ $fails -eq 0 ] || { echo "$fails bad inputs not reported"; exit 1; }
echo "all bad inputs reported"
