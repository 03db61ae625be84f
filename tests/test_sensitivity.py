"""Output sensitivities against independent sources: the linear variational equations solved by
a matrix exponential, the trim balances differentiated by hand, and the Taylor-series order of
the finite differences themselves."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from gffsim.atmosphere import isa
from gffsim.dynamics import longitudinal_derivatives
from gffsim.errors import InputError, NoSolutionError
from gffsim.inputs import doublet
from gffsim.parameters import ParameterSet
from gffsim.sensitivity import output_sensitivities
from gffsim.trim import trim

G = 9.80665
STATES = ("airspeed_mps", "alpha_rad", "theta_rad", "pitch_rate_radps", "altitude_m")


def central_jacobian(function, point, relative=1e-6):
    """d function / d point by central differences, column by column."""
    columns = []
    for j in range(point.size):
        step = relative * max(1.0, abs(point[j]))
        shift = np.zeros(point.size)
        shift[j] = step
        columns.append((function(point + shift) - function(point - shift)) / (2 * step))
    return np.stack(columns, axis=-1)


def test_fixed_start_sensitivities_solve_the_linear_variational_equations(gff14, trim_40mps):
    # From the trim with the inputs held, the nominal flight stays at the trim point, so the
    # sensitivities s = dx/dtheta obey the time-invariant variational equations
    # s' = A s + B, s(0) = 0 (A = df/dx, B = df/dtheta at the trim), whose solution is
    # s(t) = int_0^t exp(A tau) d tau B: the top-right block of exp([[A, B], [0, 0]] t).
    ps = ParameterSet(["Cm0", "CL0", "CD0", "mass_kg", "inertia_yy_kgm2", "Cm_q_per_rad"])
    theta = ps.vector(gff14)
    result = output_sensitivities(ps, gff14, theta, trim_40mps, 8.0, history_every=4)
    assert result.dy_dtheta.shape == (201, 12, 6) and result.parameter_names == ps.names
    x0, u0 = trim_40mps.state, trim_40mps.inputs
    a = central_jacobian(lambda x: longitudinal_derivatives(0.0, x, u0, gff14), x0)
    b = central_jacobian(
        lambda t: longitudinal_derivatives(0.0, x0, u0, ps.aircraft(gff14, t)), theta
    )
    block = np.zeros((6 + 6, 6 + 6))
    block[:6, :6], block[:6, 6:] = a, b
    rows = [result.output_names.index(name) for name in STATES]
    got = result.dy_dtheta[:, rows, :]
    np.testing.assert_allclose(np.diff(result.time_s), 0.04, rtol=1e-9)
    one_step = expm(block * 0.04)  # exp(M t_k) = exp(M 0.04)^k on the uniform samples
    powers = [np.eye(12)]
    for _ in result.time_s[1:]:
        powers.append(powers[-1] @ one_step)
    want = np.array([power[:5, 6:] for power in powers])
    scale = np.max(np.abs(want), axis=0)  # (outputs, parameters)
    moving = scale > 0
    error = np.max(np.abs(got - want), axis=0)
    assert np.all(error[moving] <= 1e-6 * scale[moving]), error / np.where(moving, scale, 1)
    # C_mq multiplies q, which stays zero in trim: no first-order effect at all
    assert not moving[:, 5].any() and np.all(got[:, :, 5] == 0.0)
    # the sensitivities are large and grow: dalpha/dC_m0 reaches tens of rad per unit
    assert 30.0 < result.of("alpha_rad", "Cm0")[-1] < 90.0
    # gamma = theta - alpha, in the observation model and in its sensitivities
    gamma = result.dy_dtheta[:, result.output_names.index("gamma_rad"), :]
    np.testing.assert_allclose(gamma, got[:, 2] - got[:, 1], atol=1e-6 * np.max(np.abs(gamma)))
    # the test of the reference: its final value -A^-1 B (five states, without the distance)
    # gives by hand, from C_m = 0 with q = 0 and Z_E = 0, dalpha/dC_m0 = -1 / C_m_alpha
    final = -np.linalg.solve(a[:5, :5], b[:5])
    assert final[1, 0] == pytest.approx(-1.0 / gff14.aero.cm_alpha_per_rad, rel=1e-8)


def hand_level_trim(aircraft, airspeed, altitude):
    """Alpha [rad], thrust [N], qS [N] of level flight by fixed-point iteration."""
    rho = float(isa(altitude).density_kgpm3)
    qs = 0.5 * rho * airspeed**2 * aircraft.wing_area_m2
    d = aircraft.aero
    k = 1 / (math.pi * d.oswald_efficiency * aircraft.span_m**2 / aircraft.wing_area_m2)
    alpha, thrust = 0.08, 30.0
    for _ in range(80):
        cl = (aircraft.mass_kg * G - thrust * math.sin(alpha)) / qs
        alpha = (cl - d.cl0) / d.cl_alpha_per_rad
        thrust = qs * (d.cd0 + k * cl**2) / math.cos(alpha)
    return alpha, thrust, qs, k


def test_retrimmed_sensitivities_are_those_of_the_trim_balances_by_hand(gff14, trim_40mps):
    # Each perturbed model starts in its own level trim at 40 m/s and stays there, so dy/dtheta
    # is constant and equals the implicit derivative of the two force balances
    #   F1 = T cos(a) - qS (C_D0 + k C_L^2) = 0,  F2 = T sin(a) + qS C_L - m g = 0,
    # C_L = C_L0 + C_La a: [da, dT] = -J^-1 dF/dtheta with J = d(F1, F2)/d(a, T).
    ps = ParameterSet(["CL0", "mass_kg", "Cm0"])
    result = output_sensitivities(
        ps, gff14, ps.vector(gff14), trim_40mps, 3.0, retrim=True, history_every=10
    )
    alpha, thrust, qs, k = hand_level_trim(gff14, 40.0, 100.0)
    cla = gff14.aero.cl_alpha_per_rad
    cl = gff14.aero.cl0 + cla * alpha
    jacobian = np.array(
        [
            [-thrust * math.sin(alpha) - qs * 2 * k * cl * cla, math.cos(alpha)],
            [thrust * math.cos(alpha) + qs * cla, math.sin(alpha)],
        ]
    )
    d_cl0 = -np.linalg.solve(jacobian, [-qs * 2 * k * cl, qs])
    d_mass = -np.linalg.solve(jacobian, [0.0, -G])
    for parameter, (d_alpha, _) in (("CL0", d_cl0), ("mass_kg", d_mass)):
        history = result.of("alpha_rad", parameter)
        np.testing.assert_allclose(history, d_alpha, rtol=1e-6)
        np.testing.assert_allclose(result.of("theta_rad", parameter), d_alpha, rtol=1e-6)
        # n_z = cos(alpha) in level trim (the weight, less the thrust's share, over m g)
        np.testing.assert_allclose(
            result.of("nz_g", parameter), -math.sin(alpha) * d_alpha, rtol=1e-5
        )
        assert np.max(np.abs(result.of("airspeed_mps", parameter))) < 1e-6
    assert d_cl0[0] == pytest.approx(-1.0 / cla, rel=0.02)  # nearly -1 / C_L_alpha
    # the elevator trims C_m0 away: alpha does not move (Z_E = 0 keeps thrust out of C_m)
    assert np.max(np.abs(result.of("alpha_rad", "Cm0"))) < 1e-7


def doublet_sensitivities(gff14, trim_40mps, relative_step, scheme="central"):
    ps = ParameterSet(["Cm0", "Cm_alpha_per_rad", "Cm_q_per_rad", "inertia_yy_kgm2"])
    return output_sensitivities(
        ps,
        gff14,
        ps.vector(gff14),
        trim_40mps,
        6.0,
        elevator=doublet(math.radians(2.0), 1.0, 0.5),
        relative_step=relative_step,
        scheme=scheme,
        outputs=["alpha_rad", "theta_rad", "pitch_rate_radps", "nz_g"],
    ).dy_dtheta


def test_central_differences_are_converged_and_of_second_order(gff14, trim_40mps):
    # Along a doublet (no steady state to compare with) the differences must behave as
    # their Taylor series says: central errors fall as h^2, forward errors as h.
    reference = doublet_sensitivities(gff14, trim_40mps, 1e-6)
    scale = np.max(np.abs(reference), axis=(0, 1))

    def error(relative_step, scheme="central"):
        got = doublet_sensitivities(gff14, trim_40mps, relative_step, scheme)
        return np.max(np.abs(got - reference), axis=(0, 1)) / scale

    central_4, central_5 = error(1e-4), error(1e-5)
    # h^2 where truncation dominates (C_m0, C_m_alpha; the other two sit at rounding, 1e-9)
    ratio = central_4[:2] / central_5[:2]
    assert np.all((60.0 < ratio) & (ratio < 160.0)), ratio
    # so the default 1e-6 is converged to about central_5 / 100: 1e-7 of the value or better
    assert np.all(central_5 < 1e-5)
    forward_4, forward_5 = error(1e-4, "forward"), error(1e-5, "forward")
    np.testing.assert_allclose(forward_4 / forward_5, 10.0, rtol=0.1)  # h
    assert np.all(forward_5 > central_5)


def test_every_run_meets_the_same_gusts(gff14, trim_40mps):
    # In still air from trim C_mq has no effect (q stays 0); in turbulence it damps the gust
    # response. If the runs met different gusts, the differences would be gust / h, 1e6 times
    # too large, and would change with the step; with the same gusts they converge.
    ps = ParameterSet(["Cm_q_per_rad", "Cm0"])
    theta = ps.vector(gff14)

    def fly(relative_step, seed=3):
        return output_sensitivities(
            ps,
            gff14,
            theta,
            trim_40mps,
            6.0,
            turbulence="moderate",
            seed=seed,
            relative_step=relative_step,
            outputs=["alpha_rad", "pitch_rate_radps"],
        )

    fine, coarse = fly(1e-6), fly(1e-5)
    damping = fine.of("alpha_rad", "Cm_q_per_rad")
    assert 1e-4 < np.max(np.abs(damping)) < 1e-1  # rad per unit C_mq: small, not zero
    np.testing.assert_allclose(
        coarse.dy_dtheta, fine.dy_dtheta, rtol=0, atol=1e-5 * np.max(np.abs(fine.dy_dtheta))
    )
    other = fly(1e-6, seed=4).of("alpha_rad", "Cm_q_per_rad")
    assert np.max(np.abs(other - damping)) > 0.1 * np.max(np.abs(damping))  # other gusts
    relative = fine.relative()
    np.testing.assert_array_equal(relative[:, 0, 0], damping * theta[0])


def test_bad_requests_are_input_errors(gff14, trim_40mps):
    ps = ParameterSet(["Cm0", "CD0"])
    theta = ps.vector(gff14)
    with pytest.raises(InputError, match="scheme"):
        output_sensitivities(ps, gff14, theta, trim_40mps, 1.0, scheme="backward")
    with pytest.raises(InputError, match="unknown output 'alpha_deg'"):
        output_sensitivities(ps, gff14, theta, trim_40mps, 1.0, outputs=["alpha_deg"])
    with pytest.raises(InputError, match="relative_step"):
        output_sensitivities(ps, gff14, theta, trim_40mps, 1.0, relative_step=0.5)
    with pytest.raises(InputError, match="steps must be 2 positive numbers"):
        output_sensitivities(ps, gff14, theta, trim_40mps, 1.0, steps=[1e-6, 0.0])
    with pytest.raises(InputError, match=r"parameter CD0: its step to -0\.01 leaves"):
        output_sensitivities(ps, gff14, [0.04, 0.005], trim_40mps, 1.0, steps=[1e-6, 0.015])
    with pytest.raises(InputError, match="base_inputs"):
        output_sensitivities(ps, gff14, theta, trim_40mps.state, 1.0)
    with pytest.raises(InputError, match="retrim needs a TrimResult"):
        output_sensitivities(
            ps, gff14, theta, trim_40mps.state, 1.0, base_inputs=trim_40mps.inputs, retrim=True
        )
    # (5 runs x 12 outputs + 2 parameters x 12 outputs) x 3.6e6 samples x 8 B = 2.25 GiB
    with pytest.raises(InputError, match=r"5 runs of 3\.6e\+06 samples need 2\.25 GiB"):
        output_sensitivities(ps, gff14, theta, trim_40mps, 3600.0, step_s=1e-3)
    with pytest.raises(InputError, match="duration_s = nan must be a positive number"):
        output_sensitivities(ps, gff14, theta, trim_40mps, float("nan"))
    with pytest.raises(InputError, match="turbulence needs a seed"):
        output_sensitivities(ps, gff14, theta, trim_40mps, 1.0, turbulence="light")
    with pytest.raises(InputError, match="theta has shape"):
        output_sensitivities(ps, gff14, [theta, theta], trim_40mps, 1.0)


def test_a_model_that_cannot_fly_the_run_is_named(gff14):
    slow = trim(gff14, 22.0, 100.0)  # alpha near its 16 deg limit
    ps = ParameterSet(["CL0"])
    with pytest.raises(NoSolutionError, match=r"CL0 - its step does not trim: .*alpha_max"):
        output_sensitivities(ps, gff14, [-0.01], slow, 1.0, retrim=True, steps=[0.1])
    low = trim(gff14, 40.0, 2.0)
    diving = low.state.copy()
    diving[2] -= 0.1  # theta 0.1 rad below alpha: descending at 4 m/s from 2 m
    with pytest.raises(NoSolutionError, match=r"nominal model stopped at 0\.[45]\d+ s .*\(ground"):
        output_sensitivities(ps, gff14, [-0.01], diving, 2.0, base_inputs=low.inputs)
