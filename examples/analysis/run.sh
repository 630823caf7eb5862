#!/usr/bin/env bash
# Run the analysis example and plot its analyses (needs python3-matplotlib, installed by the
# bootstrap): psi6 map of the last frame, MSD and alpha2 over all origins, the van Hove
# function at t* (the interior maximum of alpha2) with its r*, and the string-length
# distribution. Writes analysis.png into the output folder: HS_OUT, or --out DIR of
# tools/run-example.sh (default: examples/analysis/).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${HS_OUT:-$here}
HS_DECK_ONLY=1 bash "$root/tools/run-example.sh" --out "$out" analysis
ana=$root/build/hsanalyse
cd "$out"
rm -f vanhove.txt strings.txt strings_hist.txt tstar.txt
"$ana" psi6 traj.dump > psi6.txt
last=$(( $(grep -vc '^#' psi6.txt) - 1 ))
"$ana" psi6-atom traj.dump --frame "$last" > psi6_atoms.txt
# t*: the lag of the interior maximum of alpha2 among lags 1 .. a third of the run (longer
# lags have few independent origins), as hsanalyse reports it; none when alpha2 falls or rises
# throughout (then there is no cage-breaking time and nothing is taken in its place)
"$ana" msd traj.dump --plane z --lags all > msd.txt
tline=$(grep '^# t\*:' msd.txt)
if [[ "$tline" == *"peaks at lag"* ]]; then
  tstar=$(awk '{ print $7 }' <<< "$tline")
  ttime=$(sed 's/.*(time \([^)]*\)).*/\1/' <<< "$tline")
  echo "$tstar $ttime" > tstar.txt
  "$ana" vanhove traj.dump --plane z --lag "$tstar" > vanhove.txt
  rstar=$(awk -F'r\\* = ' '/r\*/ { sub(/\).*/, "", $2); print $2 }' vanhove.txt)
  echo "ANALYSIS: alpha2 peaks at lag $tstar frames (t* = $ttime time steps); r* = $rstar"
  "$ana" strings traj.dump --plane z --lag "$tstar" --rstar "$rstar" > strings.txt
  "$ana" strings traj.dump --plane z --lag "$tstar" --rstar "$rstar" --histogram 1 > strings_hist.txt
else
  echo "ANALYSIS: alpha2 has no interior maximum (${tline#\# t\*: none: }): no t*, so no van" \
    "Hove function or strings at t*"
fi
/usr/bin/python3 "$here/plot.py"
