"""StateSpaceModel against closed forms, and the Twin Otter output-error fit against SIDPAC.

- Integrators: x' = −a x + b u with a ramp input has a closed-form solution; RK4 is fourth
  order and SIDPAC's RK2-start Adams-Bashforth 3 third order (the error ratio on halving the step),
  a held (zoh) input matches the exact discretisation.
- Sensitivities: ∂x/∂a of x' = −a x is −t x0 e^{−at}.
- Estimation: a, b, the initial states of two manoeuvres and an output bias are recovered from
  closed-form data.
- Twin Otter, maneuver 018 (shared validation data): the short-period model of SIDPAC's nldyn
  with V, θ, q̂, q̄, CX, thrust, mass and inertias as measured inputs, outputs α, q and a_z with
  an a_z bias. Every estimate within 1 published standard error of the validation README table
  (within 0.45: a reimplementation gets 0.42), the colored-residual errors within 25 % of the
  published ones, the white Cramér-Rao errors and the fit errors within a few per cent of the
  note's reproduction of SIDPAC (which matched SIDPAC's own saved run to 1e-9). Started, as
  SIDPAC's totter_demo, from the xsmep-smoothed first sample, it gives the note's numbers to
  0.01 standard error, and its prediction of maneuver 017 has the transcription's rms errors.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from gffsim.errors import InputError
from gffsim.identification.output_error import ModelDivergedError, fit_output_error
from gffsim.identification.state_space import StateSpaceModel


def first_order(t, x, u, params):
    return -params[..., 0, None] * x + params[..., 1, None] * u[..., 0, None]


def observe(t, x, u, params):
    return x


def ramp_solution(t, a, b, c, x0):
    """x' = −a x + b c t, x(0) = x0."""
    particular = (b * c / a) * t - b * c / a**2
    return particular + (x0 + b * c / a**2) * np.exp(-a * t)


def ramp_model(dt, integrator="rk4", **kwargs):
    t = np.arange(0.0, 3.0 + dt / 2, dt)
    return StateSpaceModel(
        first_order,
        observe,
        [0.4],
        t,
        0.7 * t,
        parameters={"a_per_s": 2.0, "b": 1.5},
        integrator=integrator,
        **kwargs,
    )


@pytest.mark.parametrize(("integrator", "order"), [("rk4", 4), ("ab3", 3)])
def test_integrators_converge_at_their_order_to_the_closed_form(integrator, order):
    errors = []
    for dt in (0.02, 0.01):
        model = ramp_model(dt, integrator)
        y = model.outputs(model.theta0)[:, 0]
        errors.append(np.max(np.abs(y - ramp_solution(model.t_s[0], 2.0, 1.5, 0.7, 0.4))))
    assert errors[1] < (1e-9 if order == 4 else 1e-5)
    assert 2.0**order * 0.8 < errors[0] / errors[1] < 2.0**order * 1.25


def test_held_input_matches_the_exact_discretisation():
    t = np.arange(0.0, 2.0, 0.05)
    u = np.sign(np.sin(3.0 * t))
    model = StateSpaceModel(
        first_order, observe, [0.0], t, u, parameters={"a": 1.2, "b": 0.8}, interpolation="zoh"
    )
    y = model.outputs(model.theta0)[:, 0]
    decay = np.exp(-1.2 * 0.05)
    exact = np.zeros_like(t)
    for k in range(t.size - 1):
        exact[k + 1] = decay * exact[k] + 0.8 / 1.2 * (1.0 - decay) * u[k]
    np.testing.assert_allclose(y, exact, atol=1e-7)  # RK4: (ah)⁵/120 per step


@pytest.mark.parametrize(("difference", "tolerance"), [("central", 2e-5), ("forward", 1e-2)])
def test_sensitivities_against_the_analytic_derivative(difference, tolerance):
    t = np.arange(0.0, 2.0, 0.01)
    model = StateSpaceModel(
        first_order,
        observe,
        [1.0],
        t,
        np.zeros_like(t),
        parameters={"a": 1.5, "b": 0.0},
        estimate=["a"],
        difference=difference,
    )
    y, s = model.sensitivities(model.theta0)
    exact = -t * np.exp(-1.5 * t)
    np.testing.assert_allclose(y[:, 0], np.exp(-1.5 * t), atol=1e-9)
    np.testing.assert_allclose(s[:, 0, 0], exact, atol=tolerance * np.abs(exact).max())


def test_one_vectorised_run_equals_one_parameter_set_at_a_time():
    calls = {"vectorised": 0, "single": 0}

    def counting(t, x, u, params):
        calls["vectorised" if x.ndim == 2 else "single"] += 1
        return first_order(t, x, u, params)

    t = np.arange(0.0, 1.0, 0.1)
    kwargs = {"parameters": {"a": 1.0, "b": 2.0}, "output_biases": ("y1",)}
    fast = StateSpaceModel(counting, observe, [0.1], t, np.cos(t), **kwargs)
    slow = StateSpaceModel(counting, observe, [0.1], t, np.cos(t), vectorized=False, **kwargs)
    calls.update(vectorised=0, single=0)
    y_fast, s_fast = fast.sensitivities([1.1, 1.9, 0.05])
    assert calls["vectorised"] == 4 * (t.size - 1)  # one batched RK4 run of the 2·2 + 1 sets
    y_slow, s_slow = slow.sensitivities([1.1, 1.9, 0.05])
    np.testing.assert_allclose(y_fast, y_slow, rtol=1e-14)
    np.testing.assert_allclose(s_fast, s_slow, rtol=1e-12)
    np.testing.assert_array_equal(s_fast[:, 0, 2], 1.0)  # the bias, exact


def test_parameters_initial_states_of_two_manoeuvres_and_a_bias_are_recovered():
    a, b, bias = 0.9, -1.3, 0.25
    records = []
    for x0, c in ((0.5, 0.6), (-0.3, -0.4)):
        t = np.arange(0.0, 4.0, 0.04)
        records.append((t, c * t, ramp_solution(t, a, b, c, x0) + bias))
    model = StateSpaceModel(
        first_order,
        observe,
        [[0.0], [0.0]],
        [r[0] for r in records],
        [r[1] for r in records],
        parameters={"a": 2.0, "b": 0.0, "c_unused": 7.0},
        estimate=["a", "b"],
        estimate_initial_state=True,
        output_biases=["y1"],
    )
    assert model.parameter_names == ("a", "b", "initial_x1[0]", "initial_x1[1]", "bias_y1")
    assert model.segments == [(0, 100), (100, 200)]
    measured = np.concatenate([r[2] for r in records])[:, None]
    result = fit_output_error(model, measured, model.theta0, segments=model.segments)
    assert result.converged, result.reason
    np.testing.assert_allclose(result.theta, [a, b, 0.5, -0.3, bias], atol=1e-6)
    assert model.parameter_values(result.theta)["c_unused"] == 7.0


def test_a_model_on_flight_data_fits_its_channels():
    from gffsim.flightdata import FlightData

    t = 100.0 + np.arange(0.0, 3.0, 0.02)  # a log's clock: seconds since boot
    elevator = 0.05 * (t - t[0])
    q = ramp_solution(t - t[0], 1.7, -2.2, 0.05, 0.01)
    data = FlightData(
        t,
        {"elevator_rad": elevator, "pitch_rate_radps": q},
        {"elevator_rad": "rad", "pitch_rate_radps": "rad/s"},
        source="ramp.csv",
    )
    model = StateSpaceModel.from_flight_data(
        first_order,
        observe,
        data,
        inputs=["elevator_rad"],
        parameters={"a": 1.0, "b": -1.0},
        state_names=["pitch_rate_radps"],
        output_names=["pitch_rate_radps"],
    )
    assert model.x0[0][0] == q[0]  # the first sample of the state's channel
    np.testing.assert_array_equal(model.measured[:, 0], q)
    result = fit_output_error(model, model.measured, model.theta0)
    np.testing.assert_allclose(result.theta, [1.7, -2.2], rtol=1e-6)
    with pytest.raises(InputError, match="throttle"):
        StateSpaceModel.from_flight_data(
            first_order, observe, data, inputs=["throttle"], parameters={"a": 1.0, "b": 1.0}, x0=[0]
        )
    gap = FlightData(
        t,
        {"elevator_rad": np.where((t > 101.0) & (t < 101.2), np.nan, elevator)},
        {"elevator_rad": "rad"},
        source="gappy.csv",
    )
    with pytest.raises(InputError, match=r"elevator_rad of gappy.csv has a gap at 101.0"):
        StateSpaceModel.from_flight_data(
            first_order,
            observe,
            gap,
            inputs=["elevator_rad"],
            parameters={"a": 1.0, "b": 1.0},
            x0=[0],
        )


def test_a_diverging_run_raises_model_diverged():
    t = np.arange(0.0, 3.0, 0.01)

    def blow_up(t, x, u, params):
        return params[..., 0, None] * x**2  # x = 1/(1 − a t): infinite at t = 1/a

    model = StateSpaceModel(blow_up, observe, [1.0], t, np.zeros_like(t), parameters={"a": 2.0})
    with pytest.raises(ModelDivergedError):
        model.outputs([2.0])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"estimate": ["a", "nope"]}, "unknown parameter 'nope'"),
        ({"integrator": "euler"}, "integrator must be one of"),
        ({"estimate_initial_state": ["v"]}, "unknown state 'v'"),
        ({"output_biases": ["q"]}, "unknown output 'q'"),
        ({"inputs": np.full(30, np.nan)}, "NaN"),
        ({"inputs": np.zeros(29)}, "inputs of the data have shape"),
        ({"t_s": np.r_[0.0, 0.1, 0.3 + 0.1 * np.arange(28)], "integrator": "ab3"}, "uniform"),
        ({"x0": [np.nan]}, "x0 of manoeuvre 0"),
        ({"parameters": {"a": np.nan, "b": 1.0}}, "parameter a must be a finite"),
        ({"relative_step": 0.0}, "relative_step"),
    ],
)
def test_bad_model_arguments_are_named(kwargs, match):
    t = np.arange(30) * 0.1
    arguments = {"x0": [0.0], "t_s": t, "inputs": np.zeros(30), "parameters": {"a": 1.0, "b": 1.0}}
    arguments.update(kwargs)
    with pytest.raises(InputError, match=match):
        StateSpaceModel(
            first_order,
            observe,
            arguments.pop("x0"),
            arguments.pop("t_s"),
            arguments.pop("inputs"),
            **arguments,
        )


# ---- Twin Otter, maneuver 018: the short-period model of SIDPAC nldyn -----------------------

G_FTPS2 = 32.174  # SIDPAC's g, ft/s²
NAMES = ("CZ_alpha", "CZ_de", "CZ_0", "Cm_alpha", "Cm_q", "Cm_de", "Cm_0")
# validation README: SIDPAC oe + m_colores on maneuver 018
PUBLISHED = np.array([-6.7588, -0.41029, -0.44839, -1.54206, -33.232, -1.83448, -4.83e-4])
PUBLISHED_STD = np.array([0.0813, 0.0450, 6.44e-4, 0.0185, 0.9255, 0.0271, 1.98e-4])
# the reading note's reproduction of SIDPAC (section 9): white Cramér-Rao errors, rms residuals
NOTE_WHITE = np.array([0.02156, 0.01125, 3.31e-4, 0.003548, 0.1779, 0.004979, 5.46e-5, 5.31e-4])
NOTE_RMS = np.array([7.91e-4, 1.34e-3, 4.97e-3])


def totter_short_period(path):
    """nldyn's longitudinal case (runopt 1) on maneuver 018, as a StateSpaceModel.

    States α (rad) and q (rad/s); every other state (V, β, p, r, φ, θ) is its measured value,
    so the terms made of measured channels only are computed once as inputs. The derived columns
    CX (61) and q̂ (72) are used as stored, and the reference α and δe are the raw first samples
    (note §6, §10). The integration starts from the raw first sample of α and q.
    """
    from scipy.io import loadmat

    data = loadmat(path)
    fdata = data["fdata"]
    t = data["t"].ravel() - data["t"].ravel()[0]

    def column(number):  # SIDPAC's 1-based channel number
        return fdata[:, number - 1]

    deg = np.pi / 180.0
    elevator = column(14) * deg
    speed, beta = column(2), column(3) * deg
    p, r = column(5) * deg, column(7) * deg
    phi, theta = column(8) * deg, column(9) * deg
    qbar, thrust = column(27), fdata[:, 37:41].sum(axis=1)
    mass, ixx, iyy, izz, ixz = (column(k) for k in (48, 49, 50, 51, 52))
    area, chord = column(77), column(79)
    alpha_ref, elevator_ref = column(4)[0] * deg, elevator[0]
    inputs = np.column_stack(
        [
            elevator - elevator_ref,  # 0
            column(72),  # 1: q̂, measured
            speed * np.cos(beta),  # 2: V cos β, so u = (2) cos α and w = (2) sin α
            r * speed * np.sin(beta),  # 3: r v
            p * speed * np.sin(beta),  # 4: p v
            G_FTPS2 * np.sin(theta),  # 5
            G_FTPS2 * np.cos(theta) * np.cos(phi),  # 6
            (qbar * area * column(61) + thrust) / mass,  # 7: a_x = (q̄S CX + T)/m
            qbar * area / mass,  # 8: a_z = (8) CZ
            (izz - ixx) / iyy * p * r + ixz / iyy * (r * r - p * p),  # 9: inertial pitch
            qbar * area * chord / iyy,  # 10: q' = (9) + (10) Cm
            qbar * area / (mass * G_FTPS2),  # 11: a_z in g = (11) CZ
        ]
    )

    def cz(x, u, c):  # CZ = CZ_α (α − α_ref) + CZ_δe (δe − δe_ref) + CZ_0
        return c[..., 0] * (x[..., 0] - alpha_ref) + c[..., 1] * u[..., 0] + c[..., 2]

    def f(t, x, u, c):
        alpha, q = x[..., 0], x[..., 1]
        cm = c[..., 3] * (alpha - alpha_ref) + c[..., 4] * u[1] + c[..., 5] * u[0] + c[..., 6]
        u_b, w_b = u[2] * np.cos(alpha), u[2] * np.sin(alpha)
        u_dot = u[3] - q * w_b - u[5] + u[7]
        w_dot = q * u_b - u[4] + u[6] + u[8] * cz(x, u, c)
        out = np.empty_like(x)
        out[..., 0] = (u_b * w_dot - w_b * u_dot) / (u_b**2 + w_b**2)
        out[..., 1] = u[9] + u[10] * cm
        return out

    def g(t, x, u, c):
        return np.stack([x[..., 0], x[..., 1], u[..., 11] * cz(x, u, c)], axis=-1)

    # starting values: the equation-error fits of the note (§2, §9)
    start = [-6.603655, -0.193025, -0.447083, -1.47617, -36.3533, -1.86877, 0.002309]
    model = StateSpaceModel(
        f,
        g,
        [column(4)[0] * deg, column(6)[0] * deg],
        t,
        inputs,
        parameters=dict(zip(NAMES, start, strict=True)),
        output_names=("alpha_rad", "pitch_rate_radps", "a_z_g"),
        state_names=("alpha_rad", "pitch_rate_radps"),
        output_biases=("a_z_g",),
        integrator="ab3",
    )
    measured = np.column_stack([column(4) * deg, column(6) * deg, column(13)])
    return model, measured


def smoothed_first_sample(z, cutoff_hz, dt_s):
    """SIDPAC xsmep's first sample (note §6): samples 2-4 low-pass filtered one-sidedly by a
    windowed sinc at ``cutoff_hz``, a straight line through them extrapolated to sample 1."""
    n_mid = int(np.floor(z.shape[0] / 2.0 - 0.1 + 0.5))  # MATLAB round(N/2 - 0.1)
    upper = cutoff_hz + np.pi / (n_mid * dt_s)
    w, w_upper = 2.0 * np.pi * cutoff_hz, 2.0 * np.pi * upper
    k = np.arange(1, n_mid + 1) * dt_s
    h = (np.pi / (2.0 * k)) * (
        (np.sin(w_upper * k) + np.sin(w * k)) / (np.pi**2 - ((w_upper - w) * k) ** 2)
    )
    h0 = cutoff_hz + upper
    norm = h0 + 2.0 * h.sum()
    h0, h = h0 / norm, h / norm
    smoothed = [h0 * z[i] + 2.0 * h @ z[i + 1 : i + 1 + n_mid] for i in (1, 2, 3)]
    line = np.column_stack([np.ones(3), dt_s * np.arange(1, 4)])
    return np.linalg.lstsq(line, np.array(smoothed), rcond=None)[0][0]


# the note's reproduction of SIDPAC oe + m_colores (its section 9 table, with b_az last)
NOTE_ESTIMATES = np.array(
    [-6.75996, -0.408889, -0.448121, -1.54278, -33.2510, -1.83531, -4.5567e-4, -3.638e-4]
)
NOTE_COLORED = np.array([0.08011, 0.04440, 7.72e-4, 0.01767, 0.9091, 0.02680, 1.80e-4, 9.43e-4])


@functools.cache
def totter_fit(path, start):
    model, measured = totter_short_period(path)
    if start == "xsmep":  # totter_demo starts from xsmep's first α and q at 2 Hz
        model.x0 = [smoothed_first_sample(measured[:, :2], 2.0, 0.02)]
    return model, fit_output_error(model, measured, model.theta0)


@pytest.mark.parametrize("start", ["raw", "xsmep"])
def test_twin_otter_output_error_reproduces_sidpac(validation_file, start):
    _, result = totter_fit(validation_file("twin-otter/totter_lon_020213f1_018.mat"), start)
    assert result.converged, result.reason
    assert result.names == (*NAMES, "bias_a_z_g")
    sigmas = (result.theta[:7] - PUBLISHED) / PUBLISHED_STD
    assert np.all(np.abs(sigmas) < 1.0), sigmas  # the published table, within 1 σ
    assert np.all(np.abs(sigmas) < 0.45), sigmas  # (CZ_0 is the farthest: 0.40-0.42 σ)
    ratio = result.std_error[:7] / PUBLISHED_STD
    assert np.all(np.abs(ratio - 1.0) < 0.25), ratio
    np.testing.assert_allclose(result.std_error_white, NOTE_WHITE, rtol=0.03)
    np.testing.assert_allclose(list(result.fit_error.values()), NOTE_RMS, rtol=0.03)
    # colored residuals: the corrected errors are several times the white ones
    assert np.all(result.std_error[:7] > 2.0 * result.std_error_white[:7])
    assert any("Cm_q and Cm_de are correlated" in line for line in result.warnings)
    if start == "xsmep":
        # the same start as SIDPAC's run: its numbers, to 0.01 σ and 0.5 %
        scale = np.r_[PUBLISHED_STD, NOTE_COLORED[7]]
        assert np.all(np.abs(result.theta - NOTE_ESTIMATES) < 0.01 * scale)
        np.testing.assert_allclose(result.std_error, NOTE_COLORED, rtol=0.005)
        np.testing.assert_allclose(result.std_error_white, NOTE_WHITE, rtol=0.005)


def test_twin_otter_model_predicts_maneuver_017(validation_file):
    """totter_demo's prediction check: the 018 estimates on maneuver 017, biases removed."""
    model, result = totter_fit(validation_file("twin-otter/totter_lon_020213f1_018.mat"), "xsmep")
    other, measured_017 = totter_short_period(
        validation_file("twin-otter/totter_lon_020213f1_017.mat")
    )
    other.x0 = model.x0  # the demo reuses 018's initial state (017's references are its own)
    theta = result.theta.copy()
    theta[-1] = 0.0
    error = measured_017 - other.outputs(theta)
    error -= error.mean(axis=0)  # the demo removes each output's mean error (its biases)
    rms = np.sqrt((error**2).mean(axis=0))
    # SIDPAC's prediction as transcribed in numpy: 6.6e-4 rad, 1.05e-3 rad/s, 3.2e-3 g
    np.testing.assert_allclose(rms, [6.6e-4, 1.05e-3, 3.2e-3], rtol=0.03)
