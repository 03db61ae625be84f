"""Dryden turbulence against MIL-F-8785C (scales and intensities by hand, spectra by Welch's
method, variances, and the generator's gain exactly from its impulse responses), the 1-cosine
gust, reproducibility, and how gusts enter the equations."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.signal import welch

from gffsim.dynamics import State, longitudinal_derivatives
from gffsim.errors import InputError
from gffsim.simulate import simulate
from gffsim.turbulence import DiscreteGust, dryden_parameters, dryden_psd, dryden_samples
from gffsim.vehicle import FlightTestSetup

FT, KT = 0.3048, 1852 / 3600


def test_low_altitude_scales_and_intensities_by_hand():
    p = dryden_parameters(100.0, "moderate")
    h_ft = 100 / FT  # 328.08 ft
    assert p.length_w_m == pytest.approx(100.0)
    assert p.length_u_m == pytest.approx(h_ft / (0.177 + 0.000823 * h_ft) ** 1.2 * FT)
    assert p.sigma_w_mps == pytest.approx(0.1 * 30 * KT)  # W20 = 30 kt for moderate
    assert p.sigma_u_mps == pytest.approx(0.1 * 30 * KT / (0.177 + 0.000823 * h_ft) ** 0.4)
    assert dryden_parameters(100.0, "light").sigma_w_mps == pytest.approx(0.1 * 15 * KT)
    assert dryden_parameters(100.0, "severe").sigma_w_mps == pytest.approx(0.1 * 45 * KT)


def test_analytic_spectra_integrate_to_the_variance():
    p = dryden_parameters(150.0, "light")
    f = np.geomspace(1e-7, 1e4, 400001)
    phi_u, phi_w = dryden_psd(p, 40.0, f)
    assert np.trapezoid(phi_u, f) == pytest.approx(p.sigma_u_mps**2, rel=2e-3)
    assert np.trapezoid(phi_w, f) == pytest.approx(p.sigma_w_mps**2, rel=2e-3)


@pytest.fixture(scope="module")
def long_record():
    """40 hours of moderate turbulence at 100 m and 40 m/s, sampled at 10 Hz."""
    p = dryden_parameters(100.0, "moderate")
    t, u, w = dryden_samples(p, 40.0, 40 * 3600.0, 10.0, np.random.default_rng(2024))
    return p, t, u, w


def test_welch_spectra_match_the_dryden_forms_within_10_percent(long_record):
    p, _, u, w = long_record
    f, pu = welch(u, fs=10.0, nperseg=2**13)
    _, pw = welch(w, fs=10.0, nperseg=2**13)
    au, aw = dryden_psd(p, 40.0, f)
    # log-spaced bands from 3 bins above zero to 1 Hz (a tenth of the sample rate, free of
    # aliasing); each band averages enough Welch bins for a 10 % check to be meaningful
    edges = np.geomspace(f[3], 1.0, 9)
    for low, high in itertools.pairwise(edges):
        band = (f >= low) & (f < high)
        assert np.mean(pu[band] / au[band]) == pytest.approx(1.0, abs=0.10), (low, high)
        assert np.mean(pw[band] / aw[band]) == pytest.approx(1.0, abs=0.10), (low, high)


# The generator's filters in the nondimensional time s = t / T, realised here by hand from the
# MIL-F-8785C forms: H_u = sqrt(2) / (1 + p) and H_w = (1 + sqrt(3) p) / (1 + p)^2 per unit
# sigma (p = T s), u in one state and w in controllable form.
HAND_FILTERS = {
    "u": (np.array([[-1.0]]), np.array([[1.0]]), np.array([[math.sqrt(2.0)]])),
    "w": (
        np.array([[0.0, 1.0], [-1.0, -2.0]]),
        np.array([[0.0], [1.0]]),
        np.array([[1.0, 3**0.5]]),
    ),
}


def test_the_hand_filters_are_the_mil_f_8785c_transfer_functions():
    from scipy.signal import ss2tf

    num, den = ss2tf(*HAND_FILTERS["u"], np.zeros((1, 1)))
    np.testing.assert_allclose(num[0], [0.0, math.sqrt(2.0)], atol=1e-15)
    np.testing.assert_allclose(den, [1.0, 1.0], atol=1e-15)
    num, den = ss2tf(*HAND_FILTERS["w"], np.zeros((1, 1)))
    np.testing.assert_allclose(num[0], [0.0, math.sqrt(3.0), 1.0], atol=1e-15)
    np.testing.assert_allclose(den, [1.0, 2.0, 1.0], atol=1e-15)  # (1 + p)^2


@pytest.mark.parametrize("r", [1e-9, 1e-4, 0.004, 0.05, 0.4, 1.0, 3.0, 12.0, 80.0])
def test_the_closed_form_discretisation_is_the_van_loan_one(r):
    # second method: Phi = expm(A r) by scipy, and the noise covariance from the stationary
    # covariance P (scipy's continuous Lyapunov solver, A P + P A' + B B' = 0) as
    # Q = P - Phi P Phi' (the state after r from rest has covariance Q); for moderate r also the
    # Van Loan integral itself by scipy's expm (at r = 1e-9 it gives var = -7e-28 for the
    # r^3 / 3 = 3.3e-28 of the w filter's first state, at r = 12 a covariance 2e-9 off)
    from scipy.linalg import expm, solve_continuous_lyapunov

    from gffsim.turbulence import _noise_factors, _output_gains, _transitions

    phi_u, phi_w = _transitions(np.array(r), np.array(r))
    l_u, l_w = _noise_factors(np.array(r), np.array(r))
    c_u, c_w = _output_gains()
    for name, phi, q, c in (
        ("u", np.array([[phi_u]]), np.array([[l_u**2]]), np.array([[c_u]])),
        ("w", phi_w, l_w @ l_w.T, c_w[None, :]),
    ):
        a, b, c_hand = HAND_FILTERS[name]
        np.testing.assert_allclose(c, c_hand, rtol=1e-15)
        np.testing.assert_allclose(phi, expm(a * r), rtol=0, atol=1e-15)
        p = solve_continuous_lyapunov(a, -b @ b.T)
        q_hand = p - expm(a * r) @ p @ expm(a * r).T
        scale = np.sqrt(np.outer(np.diag(q), np.diag(q)))  # each entry to its own size
        assert np.max(np.abs(q - q_hand)) < 2e-15, name
        if r >= 0.05:  # below, P - Phi P Phi' loses the small entries to cancellation
            assert np.max(np.abs(q - q_hand) / scale) < 1e-11, name
        if 1e-4 <= r <= 3.0:  # beyond, scipy's expm of the Van Loan block loses the small entries
            n = a.shape[0]
            block = np.zeros((2 * n, 2 * n))
            block[:n, :n], block[:n, n:], block[n:, n:] = -a, b @ b.T, a.T
            van_loan = expm(block * r)
            q_vl = van_loan[n:, n:].T @ van_loan[:n, n:]  # Phi times the top-right block
            assert np.max(np.abs(q - q_vl) / scale) < 1e-12, (name, np.abs(q - q_vl) / scale)
    # an infinite step is the stationary covariance: 1/2 for u, diag(1/4, 1/4) for w, so
    # var = C P C' = 2/2 = 1 and 1/4 + 3/4 = 1 per unit sigma
    l_u, l_w = _noise_factors(np.array(np.inf), np.array(np.inf))
    assert l_u**2 == pytest.approx(0.5, rel=1e-15)
    np.testing.assert_allclose(l_w @ l_w.T, np.diag([0.25, 0.25]), rtol=0, atol=1e-16)


def test_variances_match_sigma_squared(long_record):
    p, _, u, w = long_record
    # The sample variance of a record D long scatters by sqrt(2 int rho^2 / D): with
    # rho_u = exp(-|tau|/T_u), T_u = 6.6 s, that is 0.95 % over 40 h; with the Dryden
    # rho_w = (1 - |tau|/(2 T_w)) exp(-|tau|/T_w), T_w = 2.5 s, 0.47 %. This record: u -0.49 %,
    # w +1.18 %; 3 % is three times the scatter of u.
    assert np.var(u) == pytest.approx(p.sigma_u_mps**2, rel=0.03)
    assert np.var(w) == pytest.approx(p.sigma_w_mps**2, rel=0.03)
    assert abs(np.mean(w)) < 0.05 * p.sigma_w_mps


def test_one_minus_cosine_gust_shape():
    gust = DiscreteGust("w", 3.0, start_s=2.0, duration_s=1.5)
    t = np.array([1.9, 2.0, 2.375, 2.75, 3.125, 3.5, 3.6])
    np.testing.assert_allclose(gust(t), [0, 0, 1.5, 3.0, 1.5, 0, 0], atol=1e-12)
    assert gust.breakpoints_s == (2.0, 3.5)
    with pytest.raises(InputError, match="component"):
        DiscreteGust("v", 1.0, 0.0, 1.0)


def test_gusts_act_on_the_air_relative_velocity(gff14, trim_40mps):
    # The moment does not care what the ground does: pitch acceleration with a gust equals the
    # still-air value at the air-relative speed and alpha. The forces are the same forces,
    # rotated from the air-relative into the inertial wind axes.
    x, u = trim_40mps.state.copy(), trim_40mps.inputs
    gust_u, gust_w = 2.0, 1.5
    u_air = x[State.AIRSPEED] * math.cos(x[State.ALPHA]) - gust_u
    w_air = x[State.AIRSPEED] * math.sin(x[State.ALPHA]) - gust_w
    air = x.copy()
    air[State.AIRSPEED], air[State.ALPHA] = math.hypot(u_air, w_air), math.atan2(w_air, u_air)
    windy = longitudinal_derivatives(0.0, x, u, gff14, gust_u_mps=gust_u, gust_w_mps=gust_w)
    still = longitudinal_derivatives(0.0, air, u, gff14)
    assert windy[State.PITCH_RATE] == pytest.approx(still[State.PITCH_RATE], rel=1e-12)
    m, g, thrust = 20.0, 9.80665, u[1]

    def aero_force(rates, state):  # from eqs 9 and 10: along-path and normal aero force [N]
        v, a, gamma = state[State.AIRSPEED], state[State.ALPHA], state[2] - state[1]
        along = m * (rates[0] + g * math.sin(gamma)) - thrust * math.cos(a)
        normal = (
            m * (v * state[State.PITCH_RATE] + g * math.cos(gamma))
            - thrust * math.sin(a)
            - m * v * rates[1]
        )
        return along, normal

    along_w, normal_w = aero_force(windy, x)
    along_s, normal_s = aero_force(still, air)
    turn = air[State.ALPHA] - x[State.ALPHA]
    assert along_w == pytest.approx(along_s * math.cos(turn) + normal_s * math.sin(turn), rel=1e-9)
    assert normal_w == pytest.approx(normal_s * math.cos(turn) - along_s * math.sin(turn), rel=1e-9)


def test_same_seed_same_turbulence_other_seed_other(gff14, trim_40mps):
    def run(seed):
        return simulate(
            gff14, trim_40mps, 8.0, setup=FlightTestSetup(turbulence="light", seed=seed)
        )

    a, b, c = run(7), run(7), run(8)
    np.testing.assert_array_equal(a.table(), b.table())
    assert np.abs(a.extra["gust_w_mps"] - c.extra["gust_w_mps"]).max() > 0.1
    assert np.abs(a.alpha_rad - c.alpha_rad).max() > 1e-4


def test_a_downdraft_gust_lowers_alpha_and_the_aircraft(gff14, trim_40mps):
    gust = DiscreteGust("w", 2.0, start_s=1.0, duration_s=2.0)
    run = simulate(gff14, trim_40mps, 10.0, setup=FlightTestSetup(gusts=(gust,)))
    at_peak = np.argmin(np.abs(run.time_s - 2.0))
    # the air-relative alpha drops by about w_g / V at once; the aircraft then sinks
    drop = run.alpha_rad[at_peak] - run.extra["air_alpha_rad"][at_peak]
    assert drop == pytest.approx(2.0 / 40.0, rel=0.1)
    assert run.altitude_m.min() < 100.0 - 0.5


def test_turbulence_outside_the_low_altitude_model_is_refused(gff14):
    with pytest.raises(InputError, match="10 to 1000 ft"):
        dryden_parameters(500.0, "light")
    with pytest.raises(InputError, match="light, moderate or severe"):
        dryden_parameters(100.0, "violent")


def test_the_wind_the_aircraft_flies_through_keeps_the_dryden_spectra():
    # the spline through the 20 Hz samples, read at 40 Hz as the integrator would, over 10 h
    from gffsim.turbulence import make_wind

    wind = make_wind(
        duration_s=36000.0, airspeed_mps=40.0, altitude_m=100.0, turbulence="moderate", seed=99
    )
    t = np.arange(0.0, 36000.0, 1 / 40)
    u, w = wind(t)
    p = wind.turbulence
    f, pu = welch(u, fs=40.0, nperseg=2**14)
    _, pw = welch(w, fs=40.0, nperseg=2**14)
    au, aw = dryden_psd(p, 40.0, f)
    edges = np.geomspace(f[3], 2.0, 9)  # up to a tenth of the 20 Hz knot rate
    for low, high in itertools.pairwise(edges):
        band = (f >= low) & (f < high)
        assert np.mean(pu[band] / au[band]) == pytest.approx(1.0, abs=0.10), (low, high)
        assert np.mean(pw[band] / aw[band]) == pytest.approx(1.0, abs=0.10), (low, high)


# --- the ramp-in of the turbulence -----------------------------------------------------------


def test_without_a_ramp_a_still_air_trim_meets_full_gusts_at_t_0(gff14, trim_40mps):
    # what the ramp is for: at full strength from t = 0, moderate turbulence moves n_z off
    # its level-trim value at once
    run = simulate(
        gff14,
        trim_40mps,
        1.0,
        setup=FlightTestSetup(turbulence="moderate", seed=11, turbulence_ramp_s=0.0),
    )
    assert abs(run.extra["gust_w_mps"][0]) > 0.05
    assert abs(run.extra["nz_g"][0] - math.cos(trim_40mps.alpha_rad)) > 0.01


@pytest.fixture(scope="module")
def ramped_and_not(gff14, trim_40mps):
    def run(ramp_s):
        setup = FlightTestSetup(turbulence="moderate", seed=11, turbulence_ramp_s=ramp_s)
        return simulate(gff14, trim_40mps, 12.0, setup=setup)

    return run(5.0), run(0.0)


def test_the_ramp_starts_the_run_at_its_still_air_trim(ramped_and_not, trim_40mps):
    ramped, _ = ramped_and_not
    assert ramped.setup.turbulence_ramp_s == 5.0  # the default
    assert ramped.extra["gust_u_mps"][0] == 0.0 and ramped.extra["gust_w_mps"][0] == 0.0
    # level trim: the aerodynamic normal force carries W cos(alpha), so n_z = cos(alpha)
    assert ramped.extra["nz_g"][0] == pytest.approx(math.cos(trim_40mps.alpha_rad), rel=1e-9)
    np.testing.assert_allclose(ramped.states[0], trim_40mps.state, rtol=0, atol=1e-12)


def test_the_ramp_is_a_raised_cosine_and_then_the_unramped_field_exactly(ramped_and_not):
    ramped, plain = ramped_and_not
    t = ramped.time_s
    expected = np.where(t < 5.0, 0.5 * (1 - np.cos(np.pi * t / 5.0)), 1.0)
    for name in ("gust_u_mps", "gust_w_mps"):
        # the same seed gives the same field; the ramp only scales it
        np.testing.assert_allclose(ramped.extra[name], expected * plain.extra[name], atol=1e-15)
        after = t >= 5.0
        np.testing.assert_array_equal(ramped.extra[name][after], plain.extra[name][after])
    # a raised cosine starts with zero slope: 10 ms in, r = (pi 0.01 / 10)^2 ~ 1e-5
    assert np.abs(ramped.extra["gust_w_mps"][1]) < 1e-4 * np.abs(plain.extra["gust_w_mps"]).max()


def test_the_ramp_is_smooth_so_n_z_moves_off_trim_gradually(ramped_and_not, trim_40mps):
    ramped, plain = ramped_and_not
    nz_trim = math.cos(trim_40mps.alpha_rad)
    early = ramped.time_s <= 0.5
    # in the first half second the ramp is below 2.5 %: n_z stays within 0.01 g of trim,
    # while the unramped run is already off by more than that at t = 0
    assert np.abs(ramped.extra["nz_g"][early] - nz_trim).max() < 0.01
    assert abs(plain.extra["nz_g"][0] - nz_trim) > 0.01


def test_discrete_gusts_are_not_ramped():
    from gffsim.turbulence import make_wind

    gust = DiscreteGust("w", 3.0, start_s=1.0, duration_s=1.0)
    common = dict(duration_s=10.0, airspeed_mps=40.0, altitude_m=100.0, turbulence="light", seed=5)
    with_gust = make_wind(**common, gusts=(gust,), ramp_s=5.0)
    without = make_wind(**common, ramp_s=5.0)
    t = np.linspace(0.0, 10.0, 1001)
    # the gust, inside the ramp, adds at its full 1-cosine shape: 3 m/s at its middle
    np.testing.assert_allclose(with_gust(t)[1] - without(t)[1], gust(t), atol=1e-12)
    assert (with_gust(1.5)[1] - without(1.5)[1]) == pytest.approx(3.0)
    assert with_gust.breakpoints_s == (1.0, 2.0, 5.0)  # the ramp's end restarts the integrator


@pytest.mark.parametrize("ramp_s", [-1.0, math.nan, math.inf, 601.0])
def test_a_bad_ramp_is_refused_naming_it(ramp_s):
    with pytest.raises(InputError, match=r"turbulence_ramp_s = .* is outside 0 to 600 s"):
        FlightTestSetup(turbulence="light", turbulence_ramp_s=ramp_s)


@pytest.mark.parametrize("rate_hz", [0.0, math.nan, 1e9])
def test_a_bad_turbulence_rate_is_refused_naming_it(rate_hz):
    with pytest.raises(InputError, match=r"turbulence_rate_hz = .* is outside 0\.1 to 1000 Hz"):
        FlightTestSetup(turbulence="light", turbulence_rate_hz=rate_hz)


def test_the_turbulence_grid_is_bounded_before_allocation():
    from gffsim.turbulence import MAX_TURBULENCE_SAMPLES

    p = dryden_parameters(100.0, "light")
    # 1e9 s at 20 Hz: this allocated 149 GiB; now refused by its count, 2e10 samples
    with pytest.raises(InputError, match=r"2e\+10 samples.* limit is 5e\+06"):
        dryden_samples(p, 40.0, 1e9, 20.0, np.random.default_rng(0))
    assert MAX_TURBULENCE_SAMPLES == 5_000_000


# --- the gain of the shaping filters, exactly ------------------------------------------------
# A record-based check (Welch, sample variance) scatters by about 1 % even over 40 h, so it
# cannot see an intensity wrong by 2 %. The generator is linear, so its impulse responses
# define it completely: fed a unit impulse instead of white noise, dryden_samples returns h_k,
# and the process it generates with white noise has the autocovariance r_m = sum_k h_k h_(k+m)
# (summed over the noise inputs) and the one-sided spectrum S(f) = 2 dt |sum_k h_k e^(-i 2 pi f
# k dt)|^2. The exact discretisation keeps the continuous covariance at every lag, so these must
# equal, to rounding, MIL-F-8785C's forms with the intensities and scales computed here by hand:
#   R_u(tau) = sigma_u^2 exp(-tau / T_u),  R_w(tau) = sigma_w^2 (1 - tau / (2 T_w)) exp(-tau / T_w),
# and the Dryden spectra folded about the sample rate (the discretisation's known effect:
# sampling aliases the continuous spectrum, S(f) = 2 sum_k Phi_two-sided(f + k fs)).


class _ImpulseNoise:
    """Stands in for np.random.Generator: its one draw of noise, shape (n, 3) (row 0 for the
    first state, row k for step k; column 0 the u filter's, 1 and 2 the w filter's), is zero but
    for a unit impulse at (row, column)."""

    def __init__(self, row: int, column: int):
        self.row, self.column = row, column

    def standard_normal(self, shape):
        out = np.zeros(shape)
        out[self.row, self.column] = 1.0
        return out


def _hand_dryden(altitude_m, intensity, airspeed_mps):
    """MIL-F-8785C low altitude, by hand: (sigma_u, sigma_w) [m/s] and (T_u, T_w) [s]."""
    h_ft = altitude_m / FT
    w20_mps = {"light": 15, "moderate": 30, "severe": 45}[intensity] * KT
    sigma_w = 0.1 * w20_mps
    sigma_u = sigma_w / (0.177 + 0.000823 * h_ft) ** 0.4
    length_u_m = h_ft / (0.177 + 0.000823 * h_ft) ** 1.2 * FT
    length_w_m = h_ft * FT
    return (sigma_u, sigma_w), (length_u_m / airspeed_mps, length_w_m / airspeed_mps)


def _folded_dryden(component, sigma, t_s, f_hz, fs_hz, terms=100_000):
    """2 sum_k Phi(f + k fs) over |k| <= terms, two-sided Phi per Hz from the Dryden form in
    x = 2 pi f T (= L Omega), plus the 1/f^2 tails beyond (sum_(k>K) 1/(k + a)^2 ~ 1/(K + 1/2
    + a), error O(K^-3)): Phi_u -> sigma^2 / (2 pi^2 T f^2), Phi_w -> 3 sigma^2 / (4 pi^2 T f^2)."""
    k = np.arange(-terms, terms + 1)
    out = []
    for f in np.atleast_1d(f_hz):
        x = 2 * np.pi * (f + k * fs_hz) * t_s
        if component == "u":
            phi, tail = 2 * sigma**2 * t_s / (1 + x**2), sigma**2 / (2 * np.pi**2 * t_s)
        else:
            phi = sigma**2 * t_s * (1 + 3 * x**2) / (1 + x**2) ** 2
            tail = 3 * sigma**2 / (4 * np.pi**2 * t_s)
        a = f / fs_hz
        beyond = tail / fs_hz**2 * (1 / (terms + 0.5 + a) + 1 / (terms + 0.5 - a))
        out.append(2 * (math.fsum(phi) + beyond))
    return np.array(out)


def dryden_gain_errors(altitude_m, intensity, airspeed_mps, rate_hz, sampler=dryden_samples):
    """Largest relative errors of the generator against MIL-F-8785C, by hand.

    Returns {(component, check): error} for components "u", "w" and checks "variance" (r_0
    against sigma^2), "lags" (r_m, m = 1..20, against R(m dt), relative to sigma^2),
    "spectrum" (S at five frequencies up to 0.45 fs against the folded Dryden spectrum) and
    "first" (the variance of the first sample against sigma^2: stationary from the start).
    """
    (sigma_u, sigma_w), (t_u, t_w) = _hand_dryden(altitude_m, intensity, airspeed_mps)
    dt = 1.0 / rate_hz
    duration_s = float(math.ceil(60.0 * max(t_u, t_w)))  # responses decay to exp(-60)
    n = math.ceil(duration_s * rate_hz) + 1
    params = dryden_parameters(altitude_m, intensity)
    responses = {"u": [], "w": []}
    first = {"u": [], "w": []}
    for row, column in itertools.product((0, 1), range(3)):
        times, u, w = sampler(params, airspeed_mps, duration_s, rate_hz, _ImpulseNoise(row, column))
        assert times.size == n
        target = first if row == 0 else responses
        target["u"].append(u if row else u[:1])
        target["w"].append(w if row else w[:1])
    lags = np.arange(1, 21)
    errors = {}
    f_hz = np.array([0.002, 0.02, 0.1, 0.25, 0.45]) * rate_hz
    for comp, sigma, t_s in (("u", sigma_u, t_u), ("w", sigma_w, t_w)):
        h = np.array(responses[comp])
        assert np.abs(h[:, -1]).max() < 1e-20 * sigma  # fully decayed: nothing is cut off
        r = [math.fsum((h[:, : n - m] * h[:, m:]).ravel()) for m in range(21)]
        tau = lags * dt
        if comp == "u":
            r_hand = sigma**2 * np.exp(-tau / t_s)
        else:
            r_hand = sigma**2 * (1 - tau / (2 * t_s)) * np.exp(-tau / t_s)
        phase = np.exp(-2j * np.pi * np.outer(f_hz, np.arange(n)) * dt)
        spectrum = 2 * dt * (np.abs(phase @ h.T) ** 2).sum(axis=1)
        errors[comp, "variance"] = abs(r[0] / sigma**2 - 1)
        errors[comp, "lags"] = float(np.max(np.abs(np.array(r[1:]) - r_hand)) / sigma**2)
        folded = _folded_dryden(comp, sigma, t_s, f_hz, rate_hz)
        errors[comp, "spectrum"] = float(np.max(np.abs(spectrum / folded - 1)))
        errors[comp, "first"] = abs(float(np.sum(np.square(first[comp]))) / sigma**2 - 1)
    return errors


def _batch_sampler(parameters, airspeed_mps, duration_s, rate_hz, rng):
    """dryden_samples' signature, but from the batch generator dryden_gusts (no ramp) on the
    grid k / rate_hz, for a batch of three aircraft whose second one draws from ``rng``."""
    from gffsim.turbulence import dryden_gusts

    grid = np.arange(math.ceil(duration_s * rate_hz) + 1) / rate_hz
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(np.random, "default_rng", lambda seed: rng if seed == 8 else _Zero())
        gusts = dryden_gusts(
            grid, airspeed_mps, parameters.altitude_m, parameters.intensity, [7, 8, 9], ramp_s=0.0
        )
    assert np.all(gusts[[0, 2]] == 0.0)
    return grid, gusts[1, :, 0], gusts[1, :, 1]


class _Zero:
    def standard_normal(self, shape):
        return np.zeros(shape)


def _wind_sampler(parameters, airspeed_mps, duration_s, rate_hz, rng):
    """dryden_samples' signature, but reading the wind the aircraft flies through (make_wind's
    spline, no ramp) at the sample times, with its noise drawn from ``rng``."""
    from gffsim.turbulence import make_wind

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(np.random, "default_rng", lambda seed: rng)
        wind = make_wind(  # make_wind draws 1 s more than the run
            duration_s=duration_s - 1.0,
            airspeed_mps=airspeed_mps,
            altitude_m=parameters.altitude_m,
            turbulence=parameters.intensity,
            rate_hz=rate_hz,
        )
    times = np.arange(math.ceil(duration_s * rate_hz) + 1) / rate_hz
    return (times, *wind(times))


GAIN_CASES = [
    (100.0, "moderate", 40.0, 10.0),
    (30.0, "light", 25.0, 20.0),
    (250.0, "severe", 60.0, 50.0),
]


@pytest.mark.parametrize(("altitude_m", "intensity", "airspeed_mps", "rate_hz"), GAIN_CASES)
def test_the_generator_has_the_mil_f_8785c_intensity_exactly(
    altitude_m, intensity, airspeed_mps, rate_hz
):
    errors = dryden_gain_errors(altitude_m, intensity, airspeed_mps, rate_hz)
    # measured: 1e-12 and below (rounding); a 2 % gain gives 4 % (see the next test)
    assert max(errors.values()) < 1e-9, errors


def test_the_wind_the_aircraft_flies_through_has_the_intensity_exactly():
    errors = dryden_gain_errors(*GAIN_CASES[0], sampler=_wind_sampler)
    assert max(errors.values()) < 1e-9, errors


@pytest.mark.parametrize(("altitude_m", "intensity", "airspeed_mps", "rate_hz"), GAIN_CASES)
def test_the_batch_generator_has_the_mil_f_8785c_intensity_exactly(
    altitude_m, intensity, airspeed_mps, rate_hz
):
    errors = dryden_gain_errors(altitude_m, intensity, airspeed_mps, rate_hz, _batch_sampler)
    assert max(errors.values()) < 1e-9, errors


@pytest.mark.parametrize("path", ["samples", "wind", "batch"])
@pytest.mark.parametrize("component", ["u", "w"])
def test_the_exact_gain_check_catches_a_2_percent_intensity_error(monkeypatch, component, path):
    # the defect this check exists for: +2 % on one filter's output gain. Every check of that
    # component must see it (4 %: the variance goes as the gain squared); the other stays exact.
    from gffsim import turbulence

    unpatched = turbulence._output_gains

    def with_gain():
        c_u, c_w = unpatched()
        return (1.02 * c_u, c_w) if component == "u" else (c_u, 1.02 * c_w)

    sampler = {"samples": dryden_samples, "wind": _wind_sampler, "batch": _batch_sampler}[path]
    monkeypatch.setattr(turbulence, "_output_gains", with_gain)
    errors = dryden_gain_errors(*GAIN_CASES[0], sampler=sampler)
    other = {"u": "w", "w": "u"}[component]
    for check in ("variance", "lags", "spectrum", "first"):
        assert errors[component, check] > 0.03, (check, errors)  # 1.02^2 - 1 = 4.04 %
        assert errors[other, check] < 1e-9, (check, errors)


def test_the_exact_gain_check_catches_a_2_percent_gain_in_the_wind_itself(monkeypatch):
    # a gain after the filters, where the aircraft reads the wind (the samples stay right)
    from gffsim.turbulence import WindField

    unpatched = WindField.__call__
    monkeypatch.setattr(
        WindField, "__call__", lambda self, t: (1.02 * unpatched(self, t)[0], unpatched(self, t)[1])
    )
    errors = dryden_gain_errors(*GAIN_CASES[0], sampler=_wind_sampler)
    assert min(errors["u", check] for check in ("variance", "lags", "spectrum")) > 0.03, errors
    assert max(errors["w", check] for check in ("variance", "lags", "spectrum")) < 1e-9, errors


# --- the batch: N aircraft on the integration grid ----------------------------------------------


def _generator_matrix(grid_s, airspeed_mps, altitude_m, intensity, patch):
    """The batch generator's gusts as a linear map of its noise: fly a batch of 3 n identical
    aircraft, each drawing a unit impulse at another (row, column) of the (n, 3) noise. Returns
    G of shape (3 n, n, 2): the gusts are y = G' e for the stacked noise e, so their covariance
    is G' G."""
    from gffsim.turbulence import dryden_gusts

    entries = list(itertools.product(range(len(grid_s)), range(3)))
    patch.setattr(np.random, "default_rng", lambda seed: _ImpulseNoise(*entries[seed]))
    seeds = np.arange(len(entries))
    return dryden_gusts(grid_s, airspeed_mps, altitude_m, intensity, seeds, ramp_s=0.0)


def _hand_covariances(grid_s, altitude_m, intensity, airspeed_mps):
    """MIL-F-8785C's R_u and R_w at every pair of grid times, by hand."""
    (sigma_u, sigma_w), (t_u, t_w) = _hand_dryden(altitude_m, intensity, airspeed_mps)
    tau = np.abs(np.subtract.outer(grid_s, grid_s))
    r_u = sigma_u**2 * np.exp(-tau / t_u)
    r_w = sigma_w**2 * (1 - tau / (2 * t_w)) * np.exp(-tau / t_w)
    return (r_u, sigma_u), (r_w, sigma_w)


UNIFORM_GRID = np.arange(41) * 0.05
# steps from 1e-7 s (a breakpoint just past a grid point) to 4 s (about 1.6 T_w), and repeats
IRREGULAR_GRID = 0.3 + np.cumsum(
    np.r_[0.0, 1e-7, 0.01, 0.01, 0.005, 0.005, np.random.default_rng(5).uniform(1e-4, 1.5, 30), 4.0]
)


@pytest.mark.parametrize(
    "grid", [UNIFORM_GRID, IRREGULAR_GRID, np.array([2.0])], ids=["uniform", "irregular", "one"]
)
@pytest.mark.parametrize(
    ("altitude_m", "intensity", "airspeed_mps"), [(100.0, "moderate", 40.0), (20.0, "severe", 18.0)]
)
def test_batch_gusts_have_the_dryden_covariance_at_every_pair_of_grid_times(
    monkeypatch, grid, altitude_m, intensity, airspeed_mps
):
    # exact, not statistical: the covariance of the generated gusts between any two grid times
    # (the first sample included) equals MIL-F-8785C's R(tau) by hand, and u and w are
    # uncorrelated; on the uniform grid through lfilter, on the irregular one step by step
    g = _generator_matrix(grid, airspeed_mps, altitude_m, intensity, monkeypatch)
    (r_u, sigma_u), (r_w, sigma_w) = _hand_covariances(grid, altitude_m, intensity, airspeed_mps)
    assert np.max(np.abs(g[:, :, 0].T @ g[:, :, 0] - r_u)) < 1e-12 * sigma_u**2
    assert np.max(np.abs(g[:, :, 1].T @ g[:, :, 1] - r_w)) < 1e-12 * sigma_w**2
    assert np.max(np.abs(g[:, :, 0].T @ g[:, :, 1])) == 0.0


@pytest.mark.parametrize("grid", [UNIFORM_GRID, IRREGULAR_GRID], ids=["uniform", "irregular"])
@pytest.mark.parametrize("component", ["u", "w"])
def test_the_batch_covariance_check_catches_a_2_percent_intensity_error(
    monkeypatch, grid, component
):
    # the intensity itself 2 % high (sigma of MIL-F-8785C's table), in the scales every path
    # reads: the covariance check of that component fails by 4 %, the other stays exact
    from gffsim import turbulence

    unpatched = turbulence._dryden_scales

    def two_percent(altitude_m, intensity):
        length_u, length_w, sigma_u, sigma_w = unpatched(altitude_m, intensity)
        if component == "u":
            return length_u, length_w, 1.02 * sigma_u, sigma_w
        return length_u, length_w, sigma_u, 1.02 * sigma_w

    monkeypatch.setattr(turbulence, "_dryden_scales", two_percent)
    g = _generator_matrix(grid, 40.0, 100.0, "moderate", monkeypatch)
    hand = dict(zip("uw", _hand_covariances(grid, 100.0, "moderate", 40.0), strict=True))
    for index, name in enumerate("uw"):
        r, sigma = hand[name]
        error = np.max(np.abs(g[:, :, index].T @ g[:, :, index] - r)) / sigma**2
        if name == component:
            assert error > 0.03, error  # 1.02^2 - 1 = 4.04 % at lag 0
        else:
            assert error < 1e-12, error


BATCH = {
    "airspeed_mps": np.array([30.0, 40.0, 55.0, 40.0, 40.0, 22.0]),
    "altitude_m": np.array([50.0, 100.0, 200.0, 100.0, 100.0, 10.0]),
    "seeds": np.array([3, 1, 4, 1, 5, 2**40]),
}
RK4_GRID = np.arange(2001) * 0.01  # 20 s at 10 ms, the batched engine's grid
STAGE_GRID = np.sort(np.r_[RK4_GRID, RK4_GRID[:-1] + 0.005, 1.2345])  # ends, middles, a switch


@pytest.mark.parametrize("grid", [RK4_GRID, STAGE_GRID], ids=["uniform", "irregular"])
def test_aircraft_i_alone_meets_row_i_of_the_batch_and_any_chunk(grid):
    from gffsim.turbulence import dryden_gusts

    batch = dryden_gusts(grid, intensity="moderate", **BATCH)
    assert batch.shape == (6, grid.size, 2)
    for i in range(6):
        alone = dryden_gusts(
            grid,
            BATCH["airspeed_mps"][i],
            BATCH["altitude_m"][i],
            "moderate",
            BATCH["seeds"][i : i + 1],
        )
        np.testing.assert_allclose(alone[0], batch[i], rtol=0, atol=1e-15)
    chunk = {name: values[2:5] for name, values in BATCH.items()}
    np.testing.assert_allclose(
        dryden_gusts(grid, intensity="moderate", **chunk), batch[2:5], rtol=0, atol=1e-15
    )
    # aircraft 1 and 3 fly the same speed, height and seed: the same gusts; 4 another seed
    np.testing.assert_array_equal(batch[1], batch[3])
    assert np.abs(batch[1] - batch[4]).max() > 0.5


def test_the_step_loop_and_lfilter_run_the_same_recursion(monkeypatch):
    # a uniform grid goes through lfilter, an irregular one through the step loop (a uniform
    # one too up to _STEP_LOOP_MAX_POINTS): on the same grid they agree to rounding.
    # The grid's steps are exact binary fractions here: the loop takes each step as it is,
    # lfilter the mean, and on k * 0.01 the steps differ by up to 3e-13 of themselves, which
    # moves the gusts by up to 8e-12 m/s
    from gffsim import turbulence

    grid = np.arange(2561) / 128.0
    filtered = turbulence.dryden_gusts(grid, intensity="severe", **BATCH)
    monkeypatch.setattr(turbulence, "_STEP_LOOP_MAX_POINTS", 10**9)
    looped = turbulence.dryden_gusts(grid, intensity="severe", **BATCH)
    np.testing.assert_allclose(filtered, looped, rtol=0, atol=1e-13)
    assert np.abs(looped).max() > 1.0


@pytest.mark.parametrize(("altitude_m", "intensity", "airspeed_mps", "rate_hz"), GAIN_CASES)
def test_the_step_loop_on_a_uniform_grid_has_the_mil_f_8785c_intensity_exactly(
    monkeypatch, altitude_m, intensity, airspeed_mps, rate_hz
):
    from gffsim import turbulence

    monkeypatch.setattr(turbulence, "_STEP_LOOP_MAX_POINTS", 10**9)
    errors = dryden_gain_errors(altitude_m, intensity, airspeed_mps, rate_hz)
    assert max(errors.values()) < 1e-9, errors


def test_the_single_run_and_the_batch_are_one_generator():
    # dryden_samples with default_rng(seed) (what make_wind draws) equals dryden_gusts of that
    # seed on the same grid, bit for bit: one implementation of the filters
    from gffsim.turbulence import dryden_gusts

    parameters = dryden_parameters(100.0, "moderate")
    times, u, w = dryden_samples(parameters, 40.0, 30.0, 20.0, np.random.default_rng(17))
    gusts = dryden_gusts(times, 40.0, 100.0, "moderate", [17], ramp_s=0.0)
    np.testing.assert_array_equal(gusts[0, :, 0], u)
    np.testing.assert_array_equal(gusts[0, :, 1], w)


@pytest.mark.parametrize("ramp_s", [0.0, 5.0])
def test_with_a_sample_rate_the_batch_meets_the_single_runs_wind_exactly(ramp_s):
    # rate_hz: samples at 20 Hz and make_wind's spline through them, read at the grid times:
    # aircraft i meets bit for bit the WindField a single run of it builds with its seed
    from gffsim.turbulence import dryden_gusts, make_wind

    batch = dryden_gusts(STAGE_GRID, intensity="moderate", ramp_s=ramp_s, rate_hz=20.0, **BATCH)
    for i in range(6):
        wind = make_wind(
            duration_s=STAGE_GRID[-1],
            airspeed_mps=BATCH["airspeed_mps"][i],
            altitude_m=BATCH["altitude_m"][i],
            turbulence="moderate",
            seed=int(BATCH["seeds"][i]),
            ramp_s=ramp_s,
        )
        u, w = wind(STAGE_GRID)
        np.testing.assert_array_equal(batch[i, :, 0], u)
        np.testing.assert_array_equal(batch[i, :, 1], w)
    # and at the sample times themselves the spline passes through the exact samples
    knots = np.arange(400) / 20.0  # the sample times k / rate_hz, as drawn
    exact = dryden_gusts(knots, intensity="moderate", ramp_s=ramp_s, **BATCH)
    splined = dryden_gusts(knots, intensity="moderate", ramp_s=ramp_s, rate_hz=20.0, **BATCH)
    np.testing.assert_allclose(splined, exact, rtol=0, atol=1e-14)


@pytest.mark.parametrize(
    ("rate_hz", "grid", "message"),
    [
        (0.0, [0.0, 1.0], r"rate_hz = 0 is outside 0\.1 to 1000 Hz"),
        (math.nan, [0.0, 1.0], "rate_hz = nan is outside"),
        (20.0, [-1.0, 1.0], "start at 0 s or later"),
    ],
)
def test_a_bad_batch_sample_rate_is_refused_naming_it(rate_hz, grid, message):
    from gffsim.turbulence import dryden_gusts

    with pytest.raises(InputError, match=message):
        dryden_gusts(grid, 40.0, 100.0, "light", [1], rate_hz=rate_hz)


def test_the_batch_ramp_is_the_raised_cosine_times_the_unramped_gusts():
    from gffsim.turbulence import dryden_gusts

    ramped = dryden_gusts(STAGE_GRID, intensity="light", ramp_s=5.0, **BATCH)
    plain = dryden_gusts(STAGE_GRID, intensity="light", ramp_s=0.0, **BATCH)
    by_hand = np.where(STAGE_GRID < 5.0, 0.5 * (1 - np.cos(np.pi * STAGE_GRID / 5.0)), 1.0)
    np.testing.assert_allclose(ramped, by_hand[None, :, None] * plain, rtol=0, atol=1e-15)
    after = STAGE_GRID >= 5.0
    np.testing.assert_array_equal(ramped[:, after], plain[:, after])
    assert np.all(ramped[:, 0] == 0.0) and np.abs(plain[:, 0]).min() > 0.0


def test_independent_seeds_give_independent_stationary_gusts():
    # statistics over 4000 aircraft (real seeds 0..3999): at t = 0, 1 and 20 s the ensemble
    # variance is sigma^2 (the start is stationary) within 3 standard errors, sqrt(2/N) = 2.2 %
    # each; neighbours in the batch are uncorrelated (|rho| < 3 / sqrt(N) = 0.047)
    from gffsim.turbulence import dryden_gusts

    count = 4000
    grid = np.array([0.0, 1.0, 20.0])
    gusts = dryden_gusts(grid, 40.0, 100.0, "moderate", np.arange(count), ramp_s=0.0)
    (sigma_u, sigma_w), (t_u, _) = _hand_dryden(100.0, "moderate", 40.0)
    tolerance = 3 * math.sqrt(2 / count)
    for index, sigma in ((0, sigma_u), (1, sigma_w)):
        values = gusts[:, :, index]
        np.testing.assert_allclose(np.mean(values**2, axis=0) / sigma**2, 1.0, atol=tolerance)
        assert abs(np.corrcoef(values[:-1, 0], values[1:, 0])[0, 1]) < 3 / math.sqrt(count)
    # and the lag-1 s correlation across the ensemble is R(1 s) / sigma^2
    rho_u = np.mean(gusts[:, 0, 0] * gusts[:, 1, 0]) / sigma_u**2
    assert rho_u == pytest.approx(math.exp(-1.0 / t_u), abs=3 / math.sqrt(count))


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"seeds": [1, -2, 3]}, "seeds must be integers, 0 or more"),
        ({"seeds": [1.5, 2.0, 3.0]}, "seeds must be integers"),
        ({"seeds": []}, "one integer seed per aircraft"),
        ({"grid_s": [0.0, 0.1, 0.1]}, "strictly increasing"),
        ({"grid_s": [0.0, math.nan]}, "finite times"),
        ({"airspeed_mps": [40.0, 0.0, 40.0]}, "aircraft 1 has 0 m/s"),
        ({"airspeed_mps": [40.0, 40.0]}, "one per aircraft \\(3\\)"),
        ({"altitude_m": [100.0, 100.0, 400.0]}, "altitude 400 m of aircraft 2 is outside"),
        ({"intensity": "violent"}, "light, moderate or severe"),
        ({"ramp_s": -1.0}, "ramp-in -1 s"),
    ],
)
def test_bad_batch_input_is_refused_naming_it(change, message):
    from gffsim.turbulence import dryden_gusts

    arguments = {
        "grid_s": [0.0, 0.1, 0.2],
        "airspeed_mps": 40.0,
        "altitude_m": 100.0,
        "intensity": "light",
        "seeds": [1, 2, 3],
        "ramp_s": 0.0,
    }
    with pytest.raises(InputError, match=message):
        dryden_gusts(**(arguments | change))


def test_the_batch_is_bounded_before_allocation(monkeypatch):
    from gffsim import turbulence

    # 10^6 aircraft on a 10^5-point grid would be 4.8 TB: refused by its count, at once
    with pytest.raises(InputError, match=r"1000000 aircraft on 100000 grid times needs 1e\+11"):
        turbulence.dryden_gusts(
            np.arange(100_000) * 0.01, 40.0, 100.0, "light", np.arange(1_000_000)
        )
    # the limit is on aircraft times grid points, inclusive
    monkeypatch.setattr(turbulence, "MAX_TURBULENCE_SAMPLES", 1000)
    grid = np.arange(100) * 0.01
    assert turbulence.dryden_gusts(grid, 40.0, 100.0, "light", np.arange(10)).shape == (10, 100, 2)
    with pytest.raises(InputError, match=r"limit is 1e\+03 per call: split the aircraft"):
        turbulence.dryden_gusts(np.arange(101) * 0.01, 40.0, 100.0, "light", np.arange(10))


@pytest.mark.parametrize("rate_hz", [None, 20.0])
@pytest.mark.parametrize("grid", [RK4_GRID, STAGE_GRID], ids=["uniform", "irregular"])
def test_the_batch_memory_is_what_the_docstring_says(grid, rate_hz):
    # dryden_gusts documents 48 bytes per aircraft per grid point at the peak, plus 72 per
    # distinct step on an irregular grid (STAGE_GRID has 16 distinct steps); with a
    # sample rate 32 per grid point and 80 per sample
    import tracemalloc

    from gffsim.turbulence import dryden_gusts

    count, grid = 200, grid[:1001]  # 10 s (STAGE_GRID: 5 s, the switch at 1.2345 s inside)
    dryden_gusts(grid[:50], 40.0, 100.0, "light", np.arange(4))  # scipy loaded before
    tracemalloc.start()
    speeds = np.linspace(30.0, 50.0, count)
    gusts = dryden_gusts(grid, speeds, 100.0, "light", np.arange(count), rate_hz=rate_hz)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    distinct = np.unique(np.diff(grid)).size
    documented = count * (48 * grid.size + 72 * distinct * (distinct < grid.size - 1))
    if rate_hz is not None:
        documented = count * (32 * grid.size + 80 * (math.ceil((grid[-1] + 1) * rate_hz) + 1))
    assert gusts.nbytes == 16 * count * grid.size
    assert peak < 1.15 * documented, (peak / (count * grid.size), distinct)


def test_the_wind_at_an_array_of_times_is_the_wind_at_each_time():
    # simulate reads the wind at all its RK4 stage times in one call: the same numbers as one
    # time at a time, ramp and gust included, in the shape of the times given
    from gffsim.turbulence import make_wind

    wind = make_wind(
        duration_s=12.0,
        airspeed_mps=40.0,
        altitude_m=100.0,
        turbulence="moderate",
        gusts=(DiscreteGust("w", 2.0, start_s=3.0, duration_s=1.0),),
        seed=21,
        ramp_s=5.0,
    )
    times = np.random.default_rng(3).uniform(0.0, 12.0, (50, 4))
    u, w = wind(times)
    assert u.shape == w.shape == (50, 4)
    one_by_one = np.array([[wind(float(t)) for t in row] for row in times])
    np.testing.assert_array_equal(u, one_by_one[..., 0])
    np.testing.assert_array_equal(w, one_by_one[..., 1])
    assert np.abs(w).max() > 0.5  # the gust and the turbulence are there
