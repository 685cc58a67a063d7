"""sliver.eval: interval and affine enclosures, bad input, and soundness against mpmath."""
import random

import mpmath
import pytest

import sliver
from sliver import Interval


def test_interval_and_affine():
    e = sliver.eval("x*(1-x)", x=(0, 1))
    assert e.interval == Interval(0, 1)
    assert e.affine.inf <= 0.0 and e.affine.sup >= 0.25 and e.affine.sup < 1
    # x - x: affine arithmetic knows both are the same x.
    assert sliver.eval("x - x", x=(-1, 1), arith="affine").affine == Interval(0, 0)
    only = sliver.eval("x^2 + y", arith="interval", x=(-1, 2), y="0.1")
    assert only.affine is None and 0.1 in only.interval
    assert sliver.eval("x", x=Interval(1, 3)).interval == Interval(1, 3)


@pytest.mark.parametrize(
    "expr, boxes, message",
    [
        ("sine(x)", {"x": (0, 1)}, "unknown function 'sine'"),
        ("x + z", {"x": (0, 1)}, "unknown variable 'z'"),
        ("x", {"x": (2, 1)}, "empty or inverted"),
        ("x +", {"x": (0, 1)}, "unexpected end"),
        ("x", {"x": (0, 1, 2)}, "expected \\(lo, hi\\)"),
    ],
)
def test_bad_input(expr, boxes, message):
    with pytest.raises(ValueError, match=message):
        sliver.eval(expr, **boxes)
    with pytest.raises(ValueError, match="arith must be"):
        sliver.eval("x", arith="exact", x=1)


UNARY = ["exp", "sin", "cos", "atan", "tanh", "sqr", "abs", "sqrt", "log"]
BINARY = ["+", "-", "*", "/"]


def random_expression(rng, depth):
    if depth == 0 or rng.random() < 0.25:
        r = rng.random()
        if r < 0.6:
            return rng.choice(["x", "y"])
        return repr(round(rng.uniform(-3, 3), rng.randint(0, 3)))
    if rng.random() < 0.4:
        return f"{rng.choice(UNARY)}({random_expression(rng, depth - 1)})"
    if rng.random() < 0.15:
        return f"({random_expression(rng, depth - 1)})^{rng.randint(0, 4)}"
    return f"({random_expression(rng, depth - 1)} {rng.choice(BINARY)} {random_expression(rng, depth - 1)})"


def mp_value(text, x, y):
    def real(f):
        # A complex value (sqrt or log of a negative number) is outside the real domain.
        def g(v):
            r = f(v)
            if not isinstance(v, mpmath.mpf) or not isinstance(r, mpmath.mpf):
                raise ValueError("outside the real domain")
            return r
        return g

    env = {"x": mpmath.mpf(x), "y": mpmath.mpf(y), "exp": real(mpmath.exp), "sin": real(mpmath.sin),
           "cos": real(mpmath.cos), "atan": real(mpmath.atan), "tanh": real(mpmath.tanh), "sqr": real(lambda v: v * v),
           "abs": real(abs), "sqrt": real(mpmath.sqrt), "log": real(mpmath.log)}
    # Decimal literals are exact in mpmath (as sliver encloses them), not the nearest double.
    import re
    py = re.sub(r"(?<![\w.])(\d+\.\d+|\d+)(?![\w.])", lambda m: f"mpmath.mpf('{m.group(1)}')", text).replace("^", "**")
    env["mpmath"] = mpmath
    return eval(py, env)  # noqa: S307 (generated text)


def test_soundness_against_mpmath():
    """Every point value of a few hundred random expressions, at 200 bits, lies in both enclosures."""
    mpmath.mp.prec = 200
    rng = random.Random(20261217)
    checked = 0
    for _ in range(300):
        text = random_expression(rng, 4)
        xs = sorted(rng.uniform(-2, 2) for _ in range(2))
        ys = sorted(rng.uniform(-2, 2) for _ in range(2))
        e = sliver.eval(text, x=tuple(xs), y=tuple(ys))
        for _ in range(4):
            px, py = rng.uniform(*xs), rng.uniform(*ys)
            try:
                v = mp_value(text, px, py)
            except (ZeroDivisionError, ValueError, OverflowError):
                continue
            if not isinstance(v, mpmath.mpf) or not mpmath.isfinite(v):
                continue  # outside the real domain (complex log/sqrt) or infinite
            for enc in (e.interval, e.affine):
                assert not enc.is_empty(), (text, px, py)
                assert mpmath.mpf(enc.inf) <= v <= mpmath.mpf(enc.sup), (text, xs, ys, px, py, enc, v)
            checked += 1
    assert checked > 600
