#!/usr/bin/env bash
# The seed study (Murdoch et al. 2012): prepare the shaken bidisperse monolayers, shake them,
# analyse, summarise and plot. Default: 3 % and 10 % small particles, 4 s of shaking each.
#   bash examples/seed_monolayer/run.sh            # default (a few minutes on 2 cores)
#   bash examples/seed_monolayer/run.sh --full     # the whole study, 40 s per run (hours)
#   bash examples/seed_monolayer/run.sh --help     # studies, durations, ranks, output folder
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exec /usr/bin/python3 "$here/study.py" "$@"
