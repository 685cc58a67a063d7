"""sliver.simulate and sliver.reproduce: trajectories as NumPy arrays, summary rows, bad input."""
import os

import numpy as np
import pytest

import sliver

SCENARIO = {"plant": {"name": "motor-rig"},
            "law": {"name": "state-feedback", "k": [1, 1]}, "Ts": 0.001, "horizon": 0.5, "seed": 5}


def test_simulate_in_memory():
    r = sliver.simulate(SCENARIO, certify_boxes=0)
    assert not r.diverged and r.out is None
    t = r.trajectory["t"]
    assert isinstance(t, np.ndarray) and len(t) > 400 and t[0] == 0
    assert all(len(v) == len(t) for v in r.trajectory.values())
    assert "metrics" in r.summary or r.summary


def test_simulate_to_directory(tmp_path):
    out = tmp_path / "run"
    r = sliver.simulate(SCENARIO, out=out, certify_boxes=0)
    assert r.out == str(out) and (out / "trajectory.csv").exists()


@pytest.mark.parametrize("scenario", [
    {"plant": "teapot", "law": "none", "Ts": 0.001, "horizon": 1},
    {"plant": "motor-rig", "law": {"name": "state-feedback", "k": [1, 1]}, "Ts": 0, "horizon": 1},
    '{"plant": "motor-rig", "law": ',
])
def test_simulate_bad_input(scenario):
    with pytest.raises(ValueError):
        sliver.simulate(scenario)


def test_reproduce_ismo_motor():
    assert "ismo-motor" in sliver.reproduce_names()
    r = sliver.reproduce("ismo-motor", certify_boxes=2000)
    assert r.rows and all({"quantity", "paper", "sliver", "note"} <= set(row) for row in r.rows)
    assert r.rows[0]["quantity"] in r.table
    for columns in r.trajectories.values():
        assert all(isinstance(v, np.ndarray) for v in columns.values())


def test_reproduce_unknown():
    with pytest.raises(ValueError, match="unknown experiment"):
        sliver.reproduce("nope")
