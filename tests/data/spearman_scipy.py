#!/usr/bin/env python3
"""Writes spearman_scipy.json: reference values of Spearman's rho and its two-sided p-value
(scipy.stats.spearmanr) and of Student's t CDF (scipy.stats.t), for the tests of
smc::study::spearman_test() and student_t_cdf() (tests/study/statistics_test.cc,
special_functions_test.cc). Run once with Debian's python3-scipy:

    /usr/bin/python3 tests/data/spearman_scipy.py > tests/data/spearman_scipy.json

The pairs are made here from a fixed NumPy seed and written out in full, so the C++ test needs
neither NumPy nor SciPy; never edit a number in the JSON to make a test pass."""
import json
import sys

import numpy as np
import scipy
from scipy import stats


def case(name, x, y):
    r = stats.spearmanr(x, y)
    return {"name": name, "x": [float(v) for v in x], "y": [float(v) for v in y],
            "rho": float(r.correlation), "p": float(r.pvalue)}


def main():
    rng = np.random.default_rng(20261229)
    cases = []
    # Independent: rho near 0, p spread over (0, 1).
    for n in (3, 4, 5, 10, 30, 200):
        cases.append(case(f"independent n={n}", rng.uniform(size=n), rng.normal(size=n)))
    # Related with noise: moderate to tiny p.
    for n, noise in ((8, 0.5), (25, 1.0), (60, 0.3), (200, 2.0), (500, 0.2), (2000, 3.0)):
        x = rng.normal(size=n)
        cases.append(case(f"related n={n} noise={noise}", x, -x + noise * rng.normal(size=n)))
    # Ties on both sides (rounded values), and a key with few levels.
    x = np.round(rng.normal(size=80), 1)
    cases.append(case("ties n=80", x, np.round(x + rng.normal(size=80), 0)))
    levels = rng.integers(0, 3, size=40).astype(float)
    cases.append(case("three levels n=40", levels, levels + rng.normal(size=40)))
    # Nearly monotone: rho near 1, p far in the tail.
    x = np.arange(100.0)
    y = x.copy()
    y[[3, 4]] = y[[4, 3]]
    cases.append(case("one swap n=100", x, y))
    student_t = []
    for dof in (1.0, 2.0, 3.0, 4.5, 10.0, 30.0, 198.0, 1e4):
        for t in (-40.0, -3.0, -1.0, -0.1, 0.0, 0.5, 2.0, 6.0, 25.0):
            student_t.append({"t": t, "dof": dof, "cdf": float(stats.t.cdf(t, dof)),
                              "two_sided": float(2.0 * stats.t.sf(abs(t), dof))})
    # One case per line.
    out = sys.stdout
    source = (f"scipy.stats.spearmanr and scipy.stats.t of SciPy {scipy.__version__} "
              "(tests/data/spearman_scipy.py)")
    out.write("{\n\"source\": " + json.dumps(source) + ",\n\"spearman\": [\n")
    out.write(",\n".join(json.dumps(c) for c in cases))
    out.write("\n],\n\"student_t\": [\n")
    out.write(",\n".join(json.dumps(c) for c in student_t))
    out.write("\n]\n}\n")


if __name__ == "__main__":
    main()
