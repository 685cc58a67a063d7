"""sliver.synth: verified solutions with NumPy in and out, enclosures as (lo, hi), bad input."""
import numpy as np
import pytest

import sliver
from sliver import synth

A = np.array([[0.0, 1.0], [-2.0, -3.0]])
I2 = np.eye(2)


def inside(x, enclosure):
    lo, hi = enclosure
    return bool(np.all(lo <= x) and np.all(x <= hi))


def tight_around(x, enclosure):
    """The enclosure is proved to hold the exact solution; the float solution lies within a few ulps."""
    lo, hi = enclosure
    return bool(np.all(lo <= hi) and np.allclose(lo, x, rtol=1e-12, atol=1e-14) and np.allclose(hi, x, rtol=1e-12, atol=1e-14))


def test_lyap():
    r = synth.lyap(A, I2)
    assert r.verified and r.positive_definite == "proved"
    # The exact solution is [[5/4, 1/4], [1/4, 1/4]] (doubles).
    assert inside(np.array([[1.25, 0.25], [0.25, 0.25]]), r.enclosure) and tight_around(r.P, r.enclosure)
    assert not inside(np.array([[1.25, 0.25], [0.25, 0.2500001]]), r.enclosure)
    assert np.allclose(A.T @ r.P + r.P @ A + I2, 0, atol=1e-12)
    dual = synth.lyap(A, I2, form="AP+PAt")
    assert np.allclose(A @ dual.P + dual.P @ A.T + I2, 0, atol=1e-12)
    # Interval data: a pair (lo, hi); the enclosure covers every solution, so it is wider.
    wide = synth.lyap((A - 1e-6, A + 1e-6), I2)
    assert wide.verified and np.all(wide.enclosure[0] <= r.enclosure[0]) and np.all(wide.enclosure[1] >= r.enclosure[1])


def test_lyap_bad_input():
    with pytest.raises(ValueError):
        synth.lyap(np.ones((2, 3)), I2)
    with pytest.raises(ValueError, match="form"):
        synth.lyap(A, I2, form="PA")
    with pytest.raises(ValueError, match="lo > hi"):
        synth.lyap((A + 1, A), I2)
    with pytest.raises(ValueError):
        synth.lyap("A", I2)


def test_care_lqr_and_lqe():
    B = np.array([[0.0], [1.0]])
    r = synth.care(A, I2, np.eye(1), B=B)
    assert r.verified and r.stabilizing == "proved" and tight_around(r.X, r.enclosure)
    assert np.allclose(r.K, B.T @ r.X)
    assert np.all(np.linalg.eigvals(A - B @ r.K).real < 0)
    C = np.array([[1.0, 0.0]])
    e = synth.care(A, I2, np.eye(1), C=C)
    assert e.L.shape == (2, 1) and np.all(np.linalg.eigvals(A - e.L @ C).real < 0)
    with pytest.raises(ValueError, match="not both"):
        synth.care(A, I2, np.eye(1), B=B, C=C)
    with pytest.raises(sliver.NoStabilizingSolution):
        synth.care(np.array([[1.0]]), np.eye(1), np.eye(1), B=np.array([[0.0]]))


def test_dnn_riccati():
    ok = synth.dnn_riccati(-np.eye(2), 0.1 * np.eye(2), np.eye(2))
    assert ok.status == "feasible" and ok.feasible and tight_around(ok.P, ok.enclosure)
    bad = synth.dnn_riccati(np.eye(2), 0.1 * np.eye(2), np.eye(2))
    assert bad.status == "infeasible" and bad.feasible is False
    with pytest.raises(ValueError):
        synth.dnn_riccati(-np.eye(2), np.array([[0.0, 1.0], [0.0, 0.0]]), np.eye(2))


def test_place():
    Ad = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    C = np.array([[1.0, 0.0]])
    r = synth.place(Ad, B, [-1, -2], C=C, observer_poles=[-5, -6])
    assert np.allclose(sorted(np.linalg.eigvals(Ad - B @ r.K).real), [-2, -1])
    assert np.allclose(sorted(np.linalg.eigvals(Ad - r.L @ C).real), [-6, -5])
    assert r.S.shape == (1, 1) and r.max_pole_error < 1e-9
    assert np.allclose(sorted(r.closed_loop_poles.real), [-2, -1])
    with pytest.raises(ValueError, match="poles"):
        synth.place(Ad, B)
    with pytest.raises(ValueError):
        synth.place(Ad, B, [-1])


def test_robust_lyap():
    spec = {"A": [["0", "1"], ["0", "alpha"]], "B": [0, "beta"],
            "params": {"alpha": ["-1.5", "4.5"], "beta": [30, 90]}}
    r = synth.robust_lyap(spec)
    assert r.proved and r.variant == "state_feedback" and r.vertices == 4
    assert r.P.shape == (2, 2) and r.k.shape == (1, 2) and r.margin > 0
    with pytest.raises(ValueError, match="not affine"):
        synth.robust_lyap({"A": [["alpha^2"]], "params": {"alpha": [0, 1]}})
    with pytest.raises(ValueError, match="unknown key"):
        synth.robust_lyap({"A": [[-1]], "Z": 1})
