"""smc.simulate(): the CLI's trajectory.csv and summary.json, as NumPy and dicts."""
import csv
import json

import numpy as np
import pytest

import smc
from conftest import EXAMPLES

EXAMPLE2 = EXAMPLES / "example2.toml"


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in row] for row in rows[1:]])


def test_simulate_matches_the_clis_trajectory_csv(run_cli, tmp_path):
    run_cli("simulate", EXAMPLE2, "--out", tmp_path / "run")
    header, data = read_csv(tmp_path / "run" / "trajectory.csv")
    r = smc.simulate(EXAMPLE2)
    assert r.column_names == header
    assert np.array_equal(r.data, data)  # Bit for bit: the CSV holds round-tripping digits.
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert r.metrics == summary["metrics"]
    assert r.verdict == summary["verdict"] and r.outcome == summary["outcome"] == "completed"


def test_out_writes_the_clis_files(tmp_path, run_cli):
    r = smc.simulate(EXAMPLE2, out=tmp_path / "py", **{"simulation.t_final": 3.0})
    # 3 s do not settle: the CLI says so with exit code 5, and writes the run all the same.
    cli = run_cli("simulate", EXAMPLE2, "--out", tmp_path / "cli", "--set",
                  "simulation.t_final=3.0", check=False)
    assert cli.returncode == 5 and not r.passed
    for name in ("trajectory.csv",):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    assert json.loads((tmp_path / "py" / "summary.json").read_text())["metrics"] == r.metrics
    with pytest.raises(smc.Error, match="force"):
        smc.simulate(EXAMPLE2, out=tmp_path / "py")  # Not empty: refused, as the CLI does.
    smc.simulate(EXAMPLE2, out=tmp_path / "py", force=True, **{"simulation.t_final": 1.0})


def test_columns_trajectory_and_metrics():
    r = smc.simulate()
    assert r.completed and r.passed
    assert set(r.columns) == set(r.column_names)
    assert r.columns["t"][0] == 0.0 and r.columns["t"][-1] == pytest.approx(15.0)
    assert r.metric("max_abs_error.h") == r.metrics["max_abs_error"]["h"]
    with pytest.raises(KeyError, match="no metric"):
        r.metric("max_abs_error.nope")
    t = r.trajectory
    try:
        import pandas
    except ImportError:
        assert t is r.columns
    else:
        assert isinstance(t, pandas.DataFrame) and list(t.columns) == r.column_names
        assert np.array_equal(t["h"].to_numpy(), r.columns["h"])
    assert r.design is not None and r.design.reaching_law == "unit_vector"


def test_metrics_only_keeps_no_trajectory_and_the_same_metrics():
    full = smc.simulate(**{"simulation.t_final": 2.0})
    lean = smc.simulate(trajectory=False, **{"simulation.t_final": 2.0})
    assert lean.data.shape[0] == 0
    assert lean.metrics == full.metrics


def test_a_diverged_run_is_a_result_not_an_exception():
    r = smc.simulate(**{"simulation.divergence_limit": 150})
    assert r.outcome == "diverged" and not r.completed and not r.passed
    assert "h" in r.message
    assert r.t_end < 15.0


def test_a_completed_run_has_an_empty_message():
    assert smc.simulate(**{"simulation.t_final": 1.0}).message == ""


def test_out_never_replaces_the_working_folder(tmp_path, monkeypatch, run_cli):
    work = tmp_path / "project" / "work"
    work.mkdir(parents=True)
    (tmp_path / "project" / "keep.txt").write_text("mine")
    monkeypatch.chdir(work)
    for out in (tmp_path / "project", work, "."):
        with pytest.raises(smc.Error, match="working folder or holds it"):
            smc.simulate(out=out, force=True, **{"simulation.t_final": 1.0})
    cli = run_cli("simulate", "--out", "..", "--force", check=False)
    assert cli.returncode != 0 and "working folder or holds it" in cli.stderr
    assert (tmp_path / "project" / "keep.txt").read_text() == "mine" and work.is_dir()
