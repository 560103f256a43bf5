"""The results of the study functions, as Python objects."""
import csv
import io
import tomllib
from types import SimpleNamespace

import numpy as np


def _frame_or_columns(columns):
    """A pandas DataFrame of `columns` (a dict of equal-length columns) when pandas is
    installed, else the dict itself."""
    try:
        import pandas
    except ImportError:
        return columns
    return pandas.DataFrame(columns, copy=False)


def _csv_columns(text):
    """CSV text as a dict of columns: numbers as float arrays (empty cells NaN), others str
    (the design columns always str: a fingerprint of hex digits may read as a number)."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    columns = {}
    for j, name in enumerate(header):
        cells = [row[j] if j < len(row) else "" for row in body]
        if name in ("design", "design_fingerprint"):  # Words and hex digits, never numbers.
            columns[name] = cells
            continue
        try:
            columns[name] = np.array([float(c) if c != "" else np.nan for c in cells])
        except ValueError:
            columns[name] = cells
    return columns


def metric(metrics, path):
    """The metric at a dotted path of summary.json's names ("tracking.h.max_abs_error")."""
    value = metrics
    for part in path.split("."):
        if not isinstance(value, dict) or part not in value:
            raise KeyError(f"no metric '{path}' (no '{part}' under it)")
        value = value[part]
    return value


class Design:
    """A finished design. Matrices are NumPy arrays; `json` is design.json, as
    `smc design --json` prints it."""

    def __init__(self, d):
        self.json = d["json"]
        self.A, self.B = d["A"], d["B"]
        self.states, self.inputs = d["states"], d["inputs"]
        self.regular_form = SimpleNamespace(**d["regular_form"])
        self.designer = d["designer"]
        self.K, self.G = d["K"], d["G"]
        self.sliding_poles = d["sliding_poles"]
        self.riccati_P = d["riccati_P"] if d["riccati_P"].size else None
        self.surface_diagnostics = d["surface_diagnostics"]
        self.reaching_law = d["reaching_law"]
        self.Phi, self.L, self.G_unit = d["Phi"], d["L"], d["G_unit"]
        self.closed_loop_poles = d["closed_loop_poles"]
        self.identity_residual = d["identity_residual"]
        self.law = SimpleNamespace(**d["law"])
        self.feedforward = SimpleNamespace(**d["feedforward"]) if d["feedforward"] else None
        self.x_op, self.u_op = d["x_op"], d["u_op"]
        self.smoothing, self.delta = d["smoothing"], d["delta"]

    def __repr__(self):
        poles = ", ".join(f"{p:.4g}" for p in self.sliding_poles)
        return (f"<smc.Design {self.designer} surface, {self.reaching_law} law; sliding poles "
                f"[{poles}]>")


class Simulation:
    """A flown run: the trajectory, the metrics and verdict of summary.json, the design."""

    def __init__(self, d):
        self.summary = d["summary"]
        self.metrics = self.summary["metrics"]
        self.verdict = self.summary.get("verdict")
        self.outcome = self.summary["outcome"]
        self.t_end = self.summary.get("t_end")
        self.message = self.summary.get("message") or ""
        self.column_names = list(d["columns"])
        #: Rows x columns, as trajectory.csv holds them.
        self.data = d["data"]
        #: Each column of the trajectory as a 1-D array, by its trajectory.csv name.
        self.columns = {name: self.data[:, j] for j, name in enumerate(self.column_names)}
        self.design = Design(d["design"]) if d["design"] is not None else None
        self.figures = d.get("figures", [])
        self.plot_note = d.get("plot_note", "")

    @property
    def completed(self):
        return self.outcome == "completed"

    @property
    def passed(self):
        return bool(self.verdict and self.verdict.get("passed"))

    @property
    def trajectory(self):
        """The trajectory as a pandas DataFrame (pandas installed) or the dict `columns`."""
        return _frame_or_columns(self.columns)

    def metric(self, path):
        """The metric at a dotted summary.json path, e.g. "tracking.h.max_abs_error"."""
        return metric(self.metrics, path)

    def __repr__(self):
        return f"<smc.Simulation {self.outcome} at t = {self.t_end}, {len(self.data)} rows>"


class Tuning:
    """A tuning: the tuned values, the verdict, tuning.json, and the tuned configuration."""

    def __init__(self, d):
        self.json = d["json"]
        self.verdict = d["verdict"]
        #: The tuned configuration as TOML text; smc.simulate() flies it as it is.
        self.tuned_toml = d["tuned_toml"]
        self.config = tomllib.loads(self.tuned_toml)
        best = self.json.get("best", {})
        self.feasible = bool(best.get("feasible"))
        self.objective = best.get("objective")
        self.values = {v["key"]: v["value"] for v in self.json.get("variables", [])
                       if "key" in v and "value" in v}

    def __repr__(self):
        return f"<smc.Tuning {self.verdict}>"


class Comparison:
    """A comparison grid flown: the table, the ranking, compare.json and compare.md."""

    def __init__(self, d):
        self.json = d["json"]
        self.markdown = d["markdown"]
        self.csv = d["csv"]
        self.ranking = self.json.get("ranking", [])
        self.columns = _csv_columns(self.csv)

    @property
    def table(self):
        """One row per variant and scenario (compare.csv), as a DataFrame or dict of columns."""
        return _frame_or_columns(self.columns)

    def __repr__(self):
        return f"<smc.Comparison {len(self.json.get('rows', []))} rows>"


class MonteCarlo:
    """A Monte Carlo run: the samples (samples.csv), montecarlo.json and report.md."""

    def __init__(self, d):
        self.json = d["json"]
        self.report = d["markdown"]
        self.csv = d["csv"]
        self.columns = _csv_columns(self.csv)

    @property
    def samples(self):
        """One row per sample, as a DataFrame or dict of columns."""
        return _frame_or_columns(self.columns)

    def __repr__(self):
        return f"<smc.MonteCarlo {len(next(iter(self.columns.values()), []))} samples>"
