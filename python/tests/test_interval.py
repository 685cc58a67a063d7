"""sliver.Interval and the elementary functions: enclosures, printing, bad input."""
import math
from fractions import Fraction

import mpmath
import pytest

import sliver
from sliver import Interval


def test_bounds_and_printing():
    x = Interval(1, 2)
    assert (x.inf, x.sup) == (1.0, 2.0)
    assert repr(x) == "Interval([1, 2])"
    assert str(Interval(0.5)) == "[0.5, 0.5]"
    # A decimal string is enclosed outward: 0.1 is not a double.
    t = Interval("0.1")
    assert t.inf < t.sup
    assert Fraction(t.inf) < Fraction(1, 10) < Fraction(t.sup)
    assert str(t) == "[0.09999999999999999, 0.1]"
    # Fewer digits: still rounded outward.
    assert t.format(3) == "[0.0999, 0.101]"
    assert Interval(-1, 2).format(2) == "[-1, 2]"
    assert (Interval(1) / 3).format(4) == "[0.3333, 0.3334]"
    assert Interval(float("-inf"), 0).format() == "[-inf, 0]"
    with pytest.raises(ValueError):
        t.format(0)


def test_arithmetic_rounds_outward():
    third = Interval(1) / 3
    assert Fraction(third.inf) < Fraction(1, 3) < Fraction(third.sup)
    s = Interval("0.1") + Interval("0.2")
    assert Fraction(s.inf) <= Fraction(3, 10) <= Fraction(s.sup)
    x = Interval(-1, 2)
    assert x * x == Interval(-2, 4)
    assert x ** 2 == Interval(0, 4)
    assert -x == Interval(-2, 1)
    assert abs(x) == Interval(0, 2)
    assert 1 - x == Interval(-1, 2)
    assert (Interval(1, 2) / Interval(0, 4)).sup == math.inf
    assert 1.5 in Interval(1, 2) and 3 not in Interval(1, 2)
    assert sliver.hull(Interval(0, 1), Interval(3, 4)) == Interval(0, 4)
    assert sliver.intersect(Interval(0, 1), Interval(3, 4)).is_empty()


@pytest.mark.parametrize("name", ["exp", "log", "sin", "cos", "tan", "atan", "tanh", "sqrt"])
def test_functions_enclose_mpmath(name):
    mpmath.mp.prec = 200
    fn, ref = getattr(sliver, name), getattr(mpmath, name)
    for v in [0.1, 0.7, 1.3, 2.9, 10.25, 1e-8]:
        y = fn(v)
        exact = ref(mpmath.mpf(v))
        assert mpmath.mpf(y.inf) <= exact <= mpmath.mpf(y.sup), (name, v, y)
        assert y.sup - y.inf <= 4 * abs(y.sup) * 2.0 ** -52 + 1e-300


def test_sigmoid_sign_spow_pi():
    assert sliver.sign(Interval(-1, 2)) == Interval(-1, 1)
    assert sliver.spow(Interval(-8), Interval("0.5")).sup < 0
    s = sliver.sigmoid(0)
    assert 0.5 in s
    p = sliver.pi()
    assert mpmath.mpf(p.inf) <= mpmath.pi <= mpmath.mpf(p.sup)
    assert sliver.log(Interval(-2, -1)).is_empty()
    assert sliver.sqrt(Interval(-1, 4)) == Interval(0, 2)
    assert sliver.sqr(Interval(-3, 1)) == Interval(0, 9)


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError, match="lo > hi"):
        Interval(2, 1)
    with pytest.raises(ValueError):
        Interval("zero point one")
    with pytest.raises(ValueError, match="NaN"):
        Interval(float("nan"))
    with pytest.raises(ValueError):
        Interval(1) + "x"
    with pytest.raises(ValueError):
        Interval(True)
    with pytest.raises(ValueError, match="no real number"):
        Interval("inf")
    assert Interval("-inf", 0).inf == -math.inf
