#!/usr/bin/env bash
# Run the analysis example and plot its analyses (needs python3-matplotlib, installed by the
# bootstrap): psi6 map of the last frame, MSD and alpha2 over all origins, the van Hove
# function at the alpha2 peak with its r*, and the string-length distribution. Writes
# examples/analysis/analysis.png.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
HS_DECK_ONLY=1 bash "$root/tools/run-example.sh" analysis
ana=$root/build/hsanalyse
cd "$here"
"$ana" psi6 traj.dump > psi6.txt
last=$(( $(grep -vc '^#' psi6.txt) - 1 ))
"$ana" psi6-atom traj.dump --frame "$last" > psi6_atoms.txt
"$ana" msd traj.dump --plane z --lags all > msd.txt
# t*: the lag of the alpha2 peak, among lags 1 .. a third of the run (longer lags have few
# independent origins)
nlag=$(grep -vc '^#' msd.txt)
tstar=$(awk -v max=$((nlag / 3)) '!/^#/ && $1 > 0 && $1 <= max { if ($5 > best) { best = $5; lag = $1 } } END { print lag }' msd.txt)
"$ana" vanhove traj.dump --plane z --lag "$tstar" > vanhove.txt
rstar=$(awk -F'r\\* = ' '/r\*/ { sub(/\).*/, "", $2); print $2 }' vanhove.txt)
echo "ANALYSIS: alpha2 peaks at lag $tstar frames; r* = $rstar"
"$ana" strings traj.dump --plane z --lag "$tstar" --rstar "$rstar" > strings.txt
"$ana" strings traj.dump --plane z --lag "$tstar" --rstar "$rstar" --histogram 1 > strings_hist.txt
/usr/bin/python3 "$here/plot.py"
