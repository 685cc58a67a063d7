"""Verified synthesis, as ``sliver synth``: NumPy arrays in (a pair (lo, hi) of arrays for interval
data), NumPy arrays out; every enclosure is a pair (lo, hi) of arrays proved to contain the solution
when ``verified``. Bad input raises ValueError; a CARE proved to have no stabilizing solution raises
NoStabilizingSolution, an undecided one UndecidedAnswer."""
import json as _json

from . import _Result, _sliver


class SynthResult(_Result):
    """The fields of ``sliver synth ... --json`` as attributes (matrices as ndarrays)."""


def lyap(A, Q, form="AtP+PA"):
    """P with A^T P + P A + Q = 0 (form "AtP+PA") or A P + P A^T + Q = 0 ("AP+PAt")."""
    return SynthResult(_sliver._lyap(A, Q, form))


def care(A, Q, R, B=None, C=None):
    """CARE A^T X + X A - X B R^-1 B^T X + Q = 0 with K = R^-1 B^T X (give B), or its dual (give C):
    the LQE gain L."""
    return SynthResult(_sliver._care(A, B, Q, R, C))


def dnn_riccati(A, R, Q):
    """P A + A^T P + P R P + Q = 0: status "feasible" (P > 0 enclosed), "infeasible" (proved) or "unknown"."""
    return SynthResult(_sliver._dnn_riccati(A, R, Q))


def place(A, B=None, poles=None, C=None, observer_poles=None):
    """Pole placement u = -K x (A, B, poles), feedforward S (with C), observer gain L (C, observer_poles)."""
    return SynthResult(_sliver._place(A, B, poles, C, observer_poles))


def robust_lyap(spec):
    """Common P (and gain k or H_p) over a parameter box: the spec dict of ``sliver synth robust-lyap``."""
    text = spec if isinstance(spec, str) else _json.dumps(spec, allow_nan=False)
    return SynthResult(_sliver._robust_lyap(text))
