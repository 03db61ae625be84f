"""The kernel's trigonometric shortcut: the RK4 stages' angles by angle addition."""

from __future__ import annotations

import numpy as np
import pytest

from gffsim.dynamics.kernel import (
    angles,
    angles_near,
    flow,
    kernel_parameters,
    local_density,
    rk4_step,
    vehicle_rates,
)


@pytest.mark.parametrize(("largest_rad", "tolerance"), [(0.06, 4e-16), (0.2, 1e-13)])
def test_angles_near_a_state_equal_numpys_cosine_and_sine(largest_rad, tolerance):
    rng = np.random.default_rng(3)
    alpha, theta = rng.uniform(-0.5, 0.5, 2000), rng.uniform(-1.5, 1.5, 2000)
    z_ref = (40.0, alpha, theta)
    turn_alpha, turn_gamma = rng.uniform(-largest_rad, largest_rad, (2, 2000))
    z = (40.0, alpha + turn_alpha, theta + turn_alpha + turn_gamma)
    found = angles_near(z, z_ref, angles(z_ref))
    gamma = z[2] - z[1]
    expected = (np.cos(z[1]), np.sin(z[1]), np.cos(gamma), np.sin(gamma))
    for got, want in zip(found, expected, strict=True):
        np.testing.assert_allclose(got, want, rtol=0, atol=tolerance)


@pytest.mark.parametrize("vehicle", [(False, False, False), (True, True, True)])
def test_an_rk4_step_is_the_textbook_step_of_the_rates(gff14, trim_40mps, vehicle):
    # the textbook classical RK4 of kernel.vehicle_rates, which evaluates every cosine and
    # sine directly (Hairer, Norsett & Wanner, Solving ODEs I, Table 1.2): the kernel's step,
    # whose stages turn the angles by addition, must agree to rounding
    p = kernel_parameters(gff14)[0]  # gff14 carries its engine and servo figures
    elevator, thrust = trim_40mps.inputs
    power = 0.6 if vehicle[1] else thrust
    z = (*trim_40mps.state, elevator, thrust, 0.0)
    z = (z[0] + 1.5, z[1] + 0.03, z[2] - 0.02, 0.4, *z[4:])  # off trim: everything moves
    h = 0.01
    commands = (elevator + 0.02, elevator + 0.02, elevator + 0.02)

    def rates(state):
        # the density at each stage's own altitude, from the atmosphere itself
        return np.array(
            vehicle_rates(
                tuple(state),
                flow(tuple(state), 0.0, 0.0, False),
                commands[0],
                power,
                local_density(state[4])[0],
                *vehicle,
                p,
            )
        )

    z0 = np.array(z)
    k1 = rates(z0)
    k2 = rates(z0 + h / 2 * k1)
    k3 = rates(z0 + h / 2 * k2)
    k4 = rates(z0 + h * k3)
    expected = z0 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    zero = (0.0, 0.0, 0.0)
    found = rk4_step(
        z, h, commands, (power,) * 3, zero, zero, False, vehicle, local_density(z[4]), p
    )[0]
    np.testing.assert_allclose(found, expected, rtol=2e-15, atol=1e-15)
