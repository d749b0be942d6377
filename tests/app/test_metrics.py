"""Figures of merit of surface Mach distributions, on distributions with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from bladegen.app.run.metrics import peak, suction_bump


def test_monotonic_acceleration_has_no_bump():
    x = np.linspace(0, 1, 200)
    assert suction_bump(x, 0.3 + 0.6 * x)["depth"] == 0.0


def test_bump_depth_and_location():
    x = np.linspace(0, 1, 2001)
    mach = 0.3 + 0.5 * x + 0.05 * np.exp(-((x - 0.1) / 0.02) ** 2)
    bump = suction_bump(x, mach)
    # the rise and fall: from the crest near x = 0.1 down to the trough that follows it
    assert bump["x_max"] == pytest.approx(0.1, abs=0.005)
    crest = mach[np.argmin(np.abs(x - bump["x_max"]))]
    trough = mach[(x > bump["x_max"]) & (x < 0.3)].min()
    assert bump["depth"] == pytest.approx(crest - trough, abs=1e-12)
    assert 0.02 < bump["depth"] < 0.05


def test_bump_ignores_order_and_nan():
    x = np.linspace(0, 1, 500)
    mach = np.sin(8 * x)
    shuffled = np.random.default_rng(1).permutation(x.size)
    m = mach[shuffled].copy()
    m[3] = np.nan
    assert suction_bump(x[shuffled], m)["depth"] == pytest.approx(suction_bump(x, mach)["depth"], abs=1e-3)


def test_peak():
    x = np.array([0.0, 0.5, 1.0])
    assert peak(x, np.array([0.2, np.nan, 0.9])) == {"mach": 0.9, "x": 1.0}
