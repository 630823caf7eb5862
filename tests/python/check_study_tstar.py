"""study.py's statistics: t* only at an interior maximum of alpha2 (the rule of hsanalyse),
never an end of the window; replicas averaged with their standard errors; a claim decided only
where the difference exceeds twice the combined standard error.
Usage: /usr/bin/python3 check_study_tstar.py <source dir>"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(sys.argv[1], "examples", "seed_monolayer"))
from study import aggregate, alpha2_peak, claims  # noqa: E402

lag = np.arange(0, 21, dtype=float)
a2 = np.exp(-0.1 * (lag - 7) ** 2)
checks = [
    (alpha2_peak(lag, a2, 1, 20), 7),        # a peak inside the window
    (alpha2_peak(lag, a2, 1, 7), None),      # the peak at the window's end
    (alpha2_peak(lag, a2, 8, 20), None),     # falling throughout
    (alpha2_peak(lag, a2, 1, 5), None),      # rising throughout
    (alpha2_peak(lag, np.ones(21), 1, 20), None),
]
# replicas: mean and standard error of what varies, constants kept, a missing key counted


def run(point, k, conc, gb, s2=None):
    r = dict(run=f"{point}_r{k}", point=point, study="baseline", conc=conc, gb_coverage_mean=gb)
    if s2 is not None:
        r["strings_ge2_per_frame"] = s2
    return r


rows = [run("c03", 1, 3, 0.20, 2.0), run("c03", 2, 3, 0.22, 2.2), run("c03", 3, 3, 0.24),
        run("c10", 1, 10, 0.44, 2.1), run("c10", 2, 10, 0.46, 2.3), run("c10", 3, 10, 0.45, 2.2)]
pts = aggregate(rows)
c03 = [p for p in pts if p["run"] == "c03"][0]
checks += [
    (round(c03["gb_coverage_mean"], 12), 0.22),
    (round(c03["gb_coverage_mean_se"], 12), round(0.02 / 3 ** 0.5, 12)),
    (c03["conc"], 3.0),
    ("conc_se" in c03, False),
    (c03["strings_ge2_per_frame_n"], 2),
    (c03["replicas"], 3),
]
res = {what: ok for what, ok, _ in claims(pts)}
# coverage rises far beyond its errors; strings (2.1 +- 0.1 against 2.2 +- 0.058) do not
checks += [
    (res["grain-boundary coverage rises with concentration"], True),
    (res["strings (2 or more) per frame rise with concentration"], None),
]
bad = [(i, got, want) for i, (got, want) in enumerate(checks) if got != want]
print("study.py alpha2_peak, aggregate, claims:", "ok" if not bad else f"FAILED {bad}")
sys.exit(1 if bad else 0)
