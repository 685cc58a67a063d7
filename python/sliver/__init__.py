"""sliver from Python: interval and affine enclosures, certified verification and paving, verified
Lyapunov/Riccati synthesis, closed-loop simulation and the papers' reproductions.

Every function calls the same C++ code as the ``sliver`` command line (docs/python.md). Specs and
scenarios are the dicts of the JSON files the CLI reads; bad input raises ValueError with the
command line's one-line message. Python floats are taken as the exact doubles they hold; decimal
strings ("0.1") are enclosed outward, as in JSON specs.
"""
import csv as _csv
import decimal as _decimal
import json as _json
import os as _os
import tempfile as _tempfile

import numpy as _np

from . import _sliver
from ._sliver import (Interval, NoStabilizingSolution, UndecidedAnswer, atan, cos, exp, hull, intersect, log, pi,
                      sigmoid, sign, sin, spow, sqr, sqrt, tan, tanh)

__all__ = ["Interval", "Enclosures", "VerifyResult", "PaveResult", "SimulateResult", "ReproduceResult",
           "NoStabilizingSolution", "UndecidedAnswer", "eval", "verify", "pave", "simulate", "reproduce", "synth",
           "builtin_spec", "builtin_spec_names", "reproduce_names", "exp", "log", "sin", "cos", "tan", "atan",
           "tanh", "sigmoid", "sqrt", "sqr", "sign", "spow", "hull", "intersect", "pi"]


def _format_interval(self, digits=6):
    """The interval with bounds rounded outward to ``digits`` significant digits ("[0.0999, 0.101]")."""
    if self.is_empty():
        return "empty"
    if not isinstance(digits, int) or digits < 1:
        raise ValueError("digits: expected an integer >= 1")

    def bound(x, rounding):
        if x in (float("inf"), float("-inf")):
            return "inf" if x > 0 else "-inf"
        d = _decimal.Context(prec=digits, rounding=rounding).plus(_decimal.Decimal(x))  # Decimal(x) is exact
        return f"{d:g}"

    return f"[{bound(self.inf, _decimal.ROUND_FLOOR)}, {bound(self.sup, _decimal.ROUND_CEILING)}]"


Interval.format = _format_interval


class _Result:
    """Fields as attributes; ``as_dict()`` gives them all."""

    def __init__(self, fields):
        self.__dict__.update(fields)

    def as_dict(self):
        return dict(self.__dict__)

    def __repr__(self):
        shown = ", ".join(f"{k}={v!r}" for k, v in self.__dict__.items() if not k.startswith("_") and k != "json")
        return f"{type(self).__name__}({shown})"


class Enclosures(_Result):
    """interval, affine: Interval enclosures of the expression over the box (None if not asked for)."""


class VerifyResult(_Result):
    """status ("proved", "refuted", "unknown", "vacuous"), exit_code (as ``sliver verify``), lyapunov,
    counts {proved, refuted, undecided, discarded}, volume_proved, volume_undecided, margin, witness
    (None or {point: ndarray, names, value_lower}), budget_exhausted, seconds, json (the --json object)."""


class PaveResult(_Result):
    """over (paved parameter names), lo and hi (N x len(over) ndarrays: the boxes), classes (N strings:
    certified, refuted, undecided, vacuous), margins (N, NaN where not certified), witnesses, counts,
    volume_fraction, lyapunov, lyapunov_note, seconds."""

    def mask(self, cls):
        """Boolean ndarray selecting the boxes of one class."""
        return _np.array([c == cls for c in self.classes], dtype=bool)


class SimulateResult(_Result):
    """trajectory (dict column -> ndarray, from trajectory.csv), summary (summary.json), diverged,
    message, files, warnings, out (the directory, or None when it was temporary)."""


class ReproduceResult(_Result):
    """rows (list of {quantity, paper, sliver, note}), table (Markdown), report (summary.json),
    trajectories (dict file stem -> dict column -> ndarray), warnings, out."""


def _spec_text(spec):
    if isinstance(spec, str):
        return spec
    if isinstance(spec, dict):
        # JSON numbers are read as their decimal text, as from a spec file: repr(float) is the
        # shortest text of the double, whose enclosure contains it.
        return _json.dumps(spec, allow_nan=False)
    raise ValueError("spec: expected a dict, a JSON file path or 'builtin:NAME'")


def eval(expr, arith="both", **boxes):  # noqa: A001 (the CLI's name)
    """Enclosures of ``expr`` over the box: each keyword is a variable, its value an Interval, a
    number, a decimal string or a pair (lo, hi). ``arith``: "interval", "affine" or "both"."""
    interval, affine = _sliver._eval(expr, boxes, arith)
    return Enclosures({"interval": interval, "affine": affine})


def verify(spec, *, threads=0, max_boxes=2_000_000, min_width=None, natural_only=False, max_memory=""):
    """Certify the Ito/Lyapunov condition of a spec (dict, path or "builtin:NAME"), as ``sliver verify``."""
    r = _sliver._verify(_spec_text(spec), threads, max_boxes, min_width or 0.0, natural_only, max_memory)
    return VerifyResult(r)


def pave(spec, over, *, min_width=None, state_min_width=None, threads=0, max_memory=""):
    """Pave the parameters ``over`` (names) of a spec, as ``sliver pave``."""
    if isinstance(over, str):
        over = over.split(",")
    r = _sliver._pave(_spec_text(spec), list(over), min_width or 0.0, state_min_width or 0.0, threads, max_memory)
    return PaveResult(r)


def _read_csv(path):
    with open(path, newline="") as f:
        rows = list(_csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    columns = {}
    for j, name in enumerate(header):
        values = [r[j] if j < len(r) else "nan" for r in body]
        try:
            columns[name] = _np.array([float(v) for v in values])
        except ValueError:
            columns[name] = _np.array(values)
    return columns


def _run_in(out, run):
    if out is not None:
        return run(_os.fspath(out)), _os.fspath(out)
    with _tempfile.TemporaryDirectory(prefix="sliver-") as tmp:
        target = _os.path.join(tmp, "out")
        return run(target), None


def simulate(scenario, *, out=None, certify_boxes=20000, allow_long=False):
    """Run a closed-loop scenario (dict or JSON text, docs/runtime.md), as ``sliver simulate``. The
    files go to ``out`` (a directory, created) or to a temporary directory that is removed."""
    text = scenario if isinstance(scenario, str) else _json.dumps(scenario, allow_nan=False)

    def run(target):
        r = _sliver._simulate(text, target, certify_boxes, allow_long)
        path = _os.path.join(target, "trajectory.csv")
        r["trajectory"] = _read_csv(path) if _os.path.exists(path) else {}
        return r

    r, where = _run_in(out, run)
    r["out"] = where
    return SimulateResult(r)


def reproduce(name, *, out=None, plots=False, certify_boxes=200000):
    """Run one experiment of ``sliver reproduce`` (reproduce_names()); its CSV files come back as arrays."""

    def run(target):
        r = _sliver._reproduce(name, target, plots, certify_boxes)
        r["trajectories"] = {}
        for root, _, files in _os.walk(target):
            for f in sorted(files):
                if f.endswith(".csv"):
                    rel = _os.path.relpath(_os.path.join(root, f), target)
                    r["trajectories"][rel[:-4]] = _read_csv(_os.path.join(root, f))
        return r

    r, where = _run_in(out, run)
    r["rows"] = r["report"].get("rows", [])
    r["out"] = where
    return ReproduceResult(r)


def builtin_spec_names():
    """Names usable as "builtin:NAME"."""
    return _sliver._builtin_spec_names().split(", ")


def builtin_spec(name):
    """The spec dict of a built-in (``sliver verify builtin:NAME``)."""
    text = _sliver._builtin_spec_text(name)
    if not text:
        raise ValueError(f"unknown built-in spec '{name}' (known: {_sliver._builtin_spec_names()})")
    return _json.loads(text)


def reproduce_names():
    return list(_sliver._reproduce_names())


from . import synth  # noqa: E402  (uses _Result above)
