"""study.py's t*: only an interior maximum of alpha2 (the rule of hsanalyse), never an end of
the window. Usage: /usr/bin/python3 check_study_tstar.py <source dir>"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(sys.argv[1], "examples", "seed_monolayer"))
from study import alpha2_peak  # noqa: E402

lag = np.arange(0, 21, dtype=float)
a2 = np.exp(-0.1 * (lag - 7) ** 2)
checks = [
    (alpha2_peak(lag, a2, 1, 20), 7),        # a peak inside the window
    (alpha2_peak(lag, a2, 1, 7), None),      # the peak at the window's end
    (alpha2_peak(lag, a2, 8, 20), None),     # falling throughout
    (alpha2_peak(lag, a2, 1, 5), None),      # rising throughout
    (alpha2_peak(lag, np.ones(21), 1, 20), None),
]
bad = [(i, got, want) for i, (got, want) in enumerate(checks) if got != want]
print("study.py alpha2_peak:", "ok" if not bad else f"FAILED {bad}")
sys.exit(1 if bad else 0)
