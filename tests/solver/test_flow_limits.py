"""The three flow-condition records (the application's solver.interface.FlowConditions, the
Euler solver's and the boundary layer's ViscousConditions) accept exactly the exit Mach numbers
and ratios of specific heats that solver.gas allows: 1 < gamma <= 5/3 for all, 0 < M2is <= 1.3
for the application and the Euler solver (transonic exits), 0 < M2is < 1 for the boundary layer."""

from __future__ import annotations

import pytest

from solver.boundary_layer import BoundaryLayerInputError, ViscousConditions
from solver.euler import EulerInputError
from solver.euler.conditions import EulerFlowConditions
from solver.gas import EXIT_MACH_MAX, GAMMA_MAX, GAMMA_MIN, SUBSONIC_EXIT_MACH_MAX
from solver.interface import FlowConditions, FlowInputError

EXIT_MACHS = (-0.1, 0.0, 1e-6, 0.5, 0.999, 1.0, 1.2, 1.3, 1.3001, 1.5)
GAMMAS = (0.9, 1.0, 1.0001, 1.4, 5.0 / 3.0, 1.7, 2.0)


def accepts(make, error) -> bool:
    try:
        make()
    except error:
        return False
    return True


@pytest.mark.parametrize("exit_mach", EXIT_MACHS)
@pytest.mark.parametrize("gamma", GAMMAS)
def test_every_record_takes_the_limits_of_solver_gas(exit_mach, gamma):
    gas = GAMMA_MIN < gamma <= GAMMA_MAX
    transonic, subsonic = gas and 0.0 < exit_mach <= EXIT_MACH_MAX, gas and 0.0 < exit_mach < SUBSONIC_EXIT_MACH_MAX
    records = {
        "solver.interface": accepts(lambda: FlowConditions(exit_mach=exit_mach, gamma=gamma), FlowInputError),
        "solver.euler": accepts(lambda: EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=exit_mach, gamma=gamma),
                                EulerInputError),
        "solver.boundary_layer": accepts(lambda: ViscousConditions(reynolds=8e5, turbulence_intensity=1.0,
                                                                   exit_mach=exit_mach, pitch=1.0, exit_angle=-60.0,
                                                                   gamma=gamma), BoundaryLayerInputError),
    }
    assert records == {"solver.interface": transonic, "solver.euler": transonic, "solver.boundary_layer": subsonic}


def test_the_boundary_layer_names_the_range_it_refuses():
    with pytest.raises(BoundaryLayerInputError, match=r"exit_mach=1\.5 is outside the allowed range \(0\.0, 1\.0\)"):
        ViscousConditions(reynolds=8e5, turbulence_intensity=1.0, exit_mach=1.5, pitch=1.0, exit_angle=-60.0)
    with pytest.raises(BoundaryLayerInputError, match=r"gamma=2\.0 is outside the allowed range \(1\.0, 1\.666"):
        ViscousConditions(reynolds=8e5, turbulence_intensity=1.0, exit_mach=0.8, pitch=1.0, exit_angle=-60.0,
                          gamma=2.0)
