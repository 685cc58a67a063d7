"""sliver.verify and sliver.pave: the CLI's verdicts, result objects, bad input."""
import math
import threading

import numpy as np
import pytest

import sliver

ITO = {"states": {"x": [-1, 1]}, "exclude": {"x": [-0.01, 0.01]}, "params": {"p": [-1.41, 1.41]},
       "drift": ["-x"], "diffusion": [["p*x"]], "V": "x^2/2", "min_width": 1e-3}


def test_builtin_vanderpol_proved():
    r = sliver.verify("builtin:vanderpol")
    assert r.status == "proved" and r.exit_code == 0 and r.lyapunov
    assert r.counts["proved"] > 0 and r.counts["refuted"] == 0
    assert r.margin < 0 and r.witness is None
    assert r.json["status"] == "proved"


def test_dict_spec_and_refutation_witness():
    r = sliver.verify(ITO)
    assert r.status == "proved"
    wide = dict(ITO, params={"p": [1.40, 1.43]})
    r = sliver.verify(wide)
    assert r.status == "refuted" and r.exit_code == 10
    w = r.witness
    assert w["names"] == ["x", "p"] and isinstance(w["point"], np.ndarray)
    # The witness violates the condition: |p| >= sqrt(2) there (L V = -x^2 (1 - p^2/2)).
    assert abs(w["point"][1]) >= math.sqrt(2) and w["value_lower"] >= 0


def test_builtin_spec_round_trip():
    assert "vanderpol" in sliver.builtin_spec_names()
    spec = sliver.builtin_spec("ito-scalar")
    assert sliver.verify(spec).status == "proved"
    with pytest.raises(ValueError, match="unknown built-in"):
        sliver.builtin_spec("nope")


@pytest.mark.parametrize(
    "spec, message",
    [
        ({"states": {"x": [-1, 1]}}, "drift"),
        (dict(ITO, V="x^2/", ), "V"),
        (dict(ITO, colour="red"), "colour"),
        ("builtin:nope", "unknown built-in spec 'nope'"),
        (42, "spec: expected"),
    ],
)
def test_verify_bad_input(spec, message):
    with pytest.raises(ValueError, match=message):
        sliver.verify(spec)


def test_pave_ito_threshold():
    r = sliver.pave("builtin:ito-scalar-pave", over=["p"], min_width=0.02)
    n = len(r.classes)
    assert r.lo.shape == (n, 1) and r.hi.shape == (n, 1) and r.margins.shape == (n,)
    assert r.counts["certified"] == r.mask("certified").sum() > 0
    assert r.counts["refuted"] == r.mask("refuted").sum() > 0
    cert = r.mask("certified")
    # Sound: certified only inside |p| < sqrt(2); refuted boxes have a witness with |p| >= sqrt(2).
    assert np.all(np.maximum(np.abs(r.lo[cert, 0]), np.abs(r.hi[cert, 0])) < math.sqrt(2))
    assert np.all(np.isfinite(r.margins[cert])) and np.all(np.isnan(r.margins[~cert]))
    for w, c in zip(r.witnesses, r.classes):
        assert (w is not None) == (c == "refuted")
        if w is not None:
            assert abs(w["point"][1]) >= math.sqrt(2)
    assert 0.6 < r.volume_fraction["certified"] < 0.72


def test_pave_bad_input():
    with pytest.raises(ValueError, match="--over: unknown variable 'q'"):
        sliver.pave("builtin:ito-scalar-pave", over=["q"])
    with pytest.raises(ValueError, match="is a state"):
        sliver.pave("builtin:ito-scalar-pave", over="x")
    with pytest.raises(ValueError, match="at least one"):
        sliver.pave("builtin:ito-scalar-pave", over=[])


def test_verify_releases_the_gil():
    """Another Python thread runs while a verification runs in C++."""
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)

    t = threading.Thread(target=count)
    t.start()
    try:
        before = len(ticks)
        r = sliver.verify("builtin:motor-rig", threads=1)
        during = len(ticks) - before
    finally:
        stop.set()
        t.join()
    assert r.status == "proved"
    assert r.seconds < 0.01 or during > 0
