"""solver.gas.prandtl_meyer against its closed-form values."""

import numpy as np
import pytest

from solver.gas import prandtl_meyer


def test_prandtl_meyer_angle_at_mach_two_and_its_limits():
    """nu(2) = sqrt(6) atan(sqrt(1/2)) - atan(sqrt(3)) = 26.3798 deg for gamma 1.4 (Anderson, Modern
    Compressible Flow, Table A.5: 26.38); nu(1) = 0, subsonic 0; nu -> (sqrt(6) - 1) 90 deg as M -> inf.
    Tolerances: round-off (1e-12 rad) at the exact values; 1e-4 rad at M = 1e6, where nu_max - nu
    = ((g+1)/(g-1) - 1)/M = 5/M to leading order (5e-6 rad)."""
    exact = np.sqrt(6.0) * np.arctan(np.sqrt(0.5)) - np.pi / 3.0
    assert prandtl_meyer(2.0) == pytest.approx(exact, abs=1e-12)
    assert np.degrees(exact) == pytest.approx(26.3798, abs=5e-5)
    assert prandtl_meyer(np.array([0.3, 1.0])) == pytest.approx([0.0, 0.0], abs=1e-15)
    assert prandtl_meyer(1e6) == pytest.approx((np.sqrt(6.0) - 1.0) * np.pi / 2.0, abs=1e-4)


def test_prandtl_meyer_angle_grows_with_mach_as_its_derivative():
    """d nu / dM = sqrt(M^2 - 1) / (M (1 + (g-1)/2 M^2)) (Anderson eq. 4.43), checked by central
    differences of step 1e-5 at M 1.1-2.5 (truncation ~1e-10, bound 1e-8)."""
    m, h, g = np.linspace(1.1, 2.5, 8), 1e-5, 1.3
    numeric = (prandtl_meyer(m + h, g) - prandtl_meyer(m - h, g)) / (2 * h)
    assert numeric == pytest.approx(np.sqrt(m**2 - 1) / (m * (1 + 0.5 * (g - 1) * m**2)), abs=1e-8)
