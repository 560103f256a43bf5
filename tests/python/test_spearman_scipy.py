"""smc montecarlo's rank correlations against SciPy: every Spearman rho and two-sided p-value of
montecarlo.json is scipy.stats.spearmanr's on the samples' own columns (samples.csv), its
interval is Fisher's z with the 1.06 variance correction, and the driver is named only when
significant after the Bonferroni correction over the keys. Needs Debian's python3-scipy
(scripts/setup.sh installs it)."""
import math

import numpy as np
import pytest

import smc
from conftest import TEMPLATE

try:
    from scipy import stats
except ImportError:  # pragma: no cover - a machine set up without scripts/setup.sh
    pytest.fail("this test needs SciPy: apt-get install python3-scipy (scripts/setup.sh does)",
                pytrace=False)

EXAMPLE = (TEMPLATE / "example.toml").read_text()

# Three plant keys: the mass and the stiffness change the response, the force limit (20 N
# nominally) hardly. The default metrics include ones that are constant in every sample.
MONTECARLO = EXAMPLE + """
[montecarlo]
samples = 160
seed = 21
[[montecarlo.parameters]]
key = "plant.params.m"
distribution = "uniform"
min = 0.7
max = 1.3
[[montecarlo.parameters]]
key = "plant.params.k"
distribution = "normal"
mean = 4.0
std = 0.8
[[montecarlo.parameters]]
key = "plant.params.force_max"
distribution = "uniform"
min = 30.0
max = 60.0
"""


@pytest.fixture(autouse=True)
def template_path(monkeypatch, template_plugins):
    monkeypatch.setenv("SMC_PLUGIN_PATH", str(template_plugins))


def fisher(rho, n, confidence=0.95):
    if n <= 3:
        return -1.0, 1.0
    if abs(rho) == 1.0:
        return rho, rho
    half = stats.norm.ppf(0.5 + confidence / 2) * math.sqrt(1.06 / (n - 3))
    return math.tanh(math.atanh(rho) - half), math.tanh(math.atanh(rho) + half)


def test_every_correlation_is_scipys(tmp_path):
    config = tmp_path / "mc.toml"
    config.write_text(MONTECARLO)
    mc = smc.montecarlo(config, threads=2)
    report = mc.json
    columns = mc.columns
    keys = list(report["spearman"])
    assert len(keys) == 3
    completed = np.array([o == "completed" for o in columns["outcome"]])
    checked = undefined = 0
    for metric, summary in report["quantiles"].items():
        values = columns[metric]
        rows = completed & np.isfinite(values)
        assert summary["defined"] == int(rows.sum())
        significant = {}
        for key in keys:
            got = report["spearman"][key][metric]
            x, y = columns[key][rows], values[rows]
            if len(y) < 3 or np.all(y == y[0]) or np.all(x == x[0]):
                assert got is None, f"{key} / {metric}: undefined, yet {got}"
                undefined += 1
                continue
            want = stats.spearmanr(x, y)
            assert got is not None, f"{key} / {metric}"
            assert got["n"] == len(y)
            assert got["rho"] == pytest.approx(want.correlation, abs=1e-13)
            assert got["p_value"] == pytest.approx(want.pvalue, rel=1e-9, abs=1e-300), \
                f"{key} / {metric}"
            assert got["ci95"] == pytest.approx(fisher(want.correlation, len(y)), abs=1e-12)
            significant[key] = want.pvalue * len(keys) < 0.05
            assert got["significant"] == significant[key]
            checked += 1
        # The driver: the significant key of the largest |rho|, or none.
        named = [k for k in significant if significant[k]]
        if named:
            best = max(named, key=lambda k: abs(report["spearman"][k][metric]["rho"]))
            assert summary["driver"] == best
            assert summary["driver_verdict"] == "significant"
        else:
            assert summary["driver"] is None
            assert summary["driver_verdict"] == ("no key is significant" if significant
                                                 else "undefined")
    # The study has both: correlations to check, and undefined ones (a constant metric).
    assert checked >= 10
    assert undefined >= 1
    # The mass or the stiffness drives the response somewhere.
    drivers = {s["driver"] for s in report["quantiles"].values()}
    assert "plant.truth.m" in drivers or "plant.truth.k" in drivers  # Sampled as the truth.
