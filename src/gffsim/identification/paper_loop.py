"""The paper's loop as a section of ``gffsim paper``: identify a synthetic flight test.

COB-2021-1010 (§5.2-6) proposes holding the wind-tunnel values fixed while flight-test system
identification estimates the rest, above all the pitch damping Cm_q that a conventional wind
tunnel cannot measure. This section rehearses that step on a synthetic flight test whose answer
is known: the GFF with derivatives that differ from Table 2 (the "truth") flies a 3-2-1-1 and
an optimised multisine on the elevator, is measured with Pixhawk-class sensor noise, and
output-error maximum likelihood (:func:`gffsim.identification.identify_aircraft`) estimates
CD0, CL0, Cm0, Cm_alpha, Cm_q and Cm_delta_e with CL_alpha held at the wind-tunnel value of
the model file (with ``[aerodynamics.tables]``, those of them the tables leave, the tables held
as the wind tunnel gave them). The flight is flown twice, in still air and in light Dryden
turbulence, since output error assumes that the only noise is the sensors' (Klein & Morelli
ch. 6): the second flight shows what unmeasured gusts do to the estimates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from gffsim.aircraft.model import Aircraft

if TYPE_CHECKING:
    from gffsim.identification.aircraft_model import AircraftIdentification

__all__ = ["LOOP_FACTORS", "LOOP_FLIGHT", "LoopCase", "LoopFlight", "paper_section"]

LOOP_ESTIMATE = (
    "CD0",
    "CL0",
    "Cm0",
    "Cm_alpha_per_rad",
    "Cm_q_per_rad",
    "Cm_delta_e_per_rad",
)
LOOP_FACTORS: dict[str, float] = {
    "CD0": 1.2,
    "CL0": 1.0,
    "Cm0": 0.9,
    "Cm_alpha_per_rad": 1.5,
    "Cm_q_per_rad": 1.3,
    "Cm_delta_e_per_rad": 1.15,
}
"""The truth: each estimated coefficient of the model file (Table 2) times this factor."""


@dataclass(frozen=True)
class LoopFlight:
    """The synthetic flight test: trim, sample rate, the two manoeuvres and the noise seed.

    Attributes
    ----------
    airspeed_mps, altitude_m
        The trim, level [m/s], [m].
    rate_hz, duration_s
        Sample rate [Hz] and length [s].
    u3211_amplitude_deg, u3211_start_s, u3211_unit_s
        The 3-2-1-1 on the elevator [deg], its start and unit pulse [s].
    multisine_start_s, multisine_duration_s, multisine_band_hz, multisine_amplitude_deg
        The multisine on the elevator: start [s], length [s], band [Hz], peak [deg].
    seed
        Seed of the sensor noise and the turbulence.
    """

    airspeed_mps: float = 40.0
    altitude_m: float = 100.0
    rate_hz: float = 50.0
    duration_s: float = 20.0
    u3211_amplitude_deg: float = 0.5
    u3211_start_s: float = 1.0
    u3211_unit_s: float = 0.3
    multisine_start_s: float = 8.0
    multisine_duration_s: float = 10.0
    multisine_band_hz: tuple[float, float] = (0.2, 2.0)
    multisine_amplitude_deg: float = 0.4
    seed: int = 7


LOOP_FLIGHT = LoopFlight()


FIGURE = "fig_identification_fit.png"


@dataclass(frozen=True)
class LoopCase:
    """One identified synthetic flight.

    Attributes
    ----------
    label
        ``"still air"`` or ``"light turbulence"``.
    truth
        The true value of each estimated coefficient [SI, rad].
    fit
        The identification (:class:`~gffsim.identification.aircraft_model.AircraftIdentification`).
    """

    label: str
    truth: dict[str, float]
    fit: AircraftIdentification


def _elevator(multisine: np.ndarray) -> np.ndarray:
    from gffsim.inputs import three_two_one_one

    f = LOOP_FLIGHT
    t = np.arange(round(f.duration_s * f.rate_hz) + 1) / f.rate_hz
    u = three_two_one_one(math.radians(f.u3211_amplitude_deg), f.u3211_start_s, f.u3211_unit_s)(t)
    first = round(f.multisine_start_s * f.rate_hz)
    u[first : first + multisine.size] += multisine
    return np.asarray(u)


def paper_section(out_dir: Path, aircraft: Aircraft) -> tuple[str, dict[str, Path]]:
    """Fly, identify and report the synthetic flight test; write the figure of its fit.

    Parameters
    ----------
    out_dir
        Existing folder for :data:`FIGURE`.
    aircraft
        The model file's aircraft: the prior and the held values (CL_alpha from the wind
        tunnel).

    Returns
    -------
    tuple
        The Markdown (a ``##`` section whose image is referenced by file name) and the files
        written, ``{"fig_identification": path}``.
    """
    from gffsim.identification.aircraft_model import identify_aircraft
    from gffsim.identification.input_design import orthogonal_multisines
    from gffsim.identification.synthetic import DEFAULT_NOISE, synthetic_flight
    from gffsim.parameters import ParameterSet
    from gffsim.plotting_identification import plot_output_error_fit

    f = LOOP_FLIGHT
    names = _estimable(aircraft)
    ps = ParameterSet(names)
    prior = ps.vector(aircraft)
    truth_theta = prior * np.array([LOOP_FACTORS[n] for n in names])
    truth_aircraft = ps.aircraft(aircraft, truth_theta)
    truth = dict(zip(names, truth_theta.tolist(), strict=True))
    multisine = orthogonal_multisines(
        1,
        f.multisine_duration_s,
        1.0 / f.rate_hz,
        f.multisine_band_hz,
        amplitudes=math.radians(f.multisine_amplitude_deg),
        starts=1,  # the Schroeder start: for one input its peak factor is 1.008 already
    )
    elevator = _elevator(multisine.signals[:, 0])
    cases = []
    for label, turbulence in (("still air", None), ("light turbulence", "light")):
        data = synthetic_flight(
            truth_aircraft,
            elevator,
            f.rate_hz,
            airspeed_mps=f.airspeed_mps,
            altitude_m=f.altitude_m,
            seed=f.seed,
            turbulence=turbulence,
            source=f"synthetic flight test ({label})",
        )
        fit = identify_aircraft(aircraft, data, names, estimate_initial_state=True)
        cases.append(LoopCase(label, truth, fit))
    figure_path = Path(out_dir) / FIGURE
    plot_output_error_fit(
        cases[0].fit,
        figure_path,
        title="The paper's loop: output-error fit of the synthetic flight test (still air)",
    )
    text = _markdown(cases, aircraft, multisine.relative_peak_factors[0], DEFAULT_NOISE)
    return text, {"fig_identification": figure_path}


_COUNT_WORDS = {1: "one", 2: "two", 3: "three", 4: "four", 5: "five", 6: "six"}


def _estimable(aircraft: Aircraft) -> list[str]:
    """:data:`LOOP_ESTIMATE` without the coefficients the aircraft's tables replace (held with
    the tables, as wind-tunnel values)."""
    from gffsim.parameters import acting

    return list(acting(LOOP_ESTIMATE, aircraft))


def _held_text(aircraft: Aircraft) -> str:
    """What the loop holds at the wind tunnel's values, in words."""
    tables = aircraft.aero_tables
    if tables is None or tables.lift is None:
        return (
            "C_L_alpha held at the wind-tunnel value of the model file "
            f"({aircraft.aero.cl_alpha_per_rad:.4f} /rad)"
        )
    given = {
        "lift": "C_L",
        "drag": "C_D",
        "pitching_moment": "C_m",
        "pitching_moment_elevator": "C_m",
    }
    listed = ", ".join(dict.fromkeys(given[axis] for axis in tables.axes))
    return f"the model file's tables ({listed} against alpha) held as the wind tunnel gave them"


def _markdown(cases: list[LoopCase], aircraft: Aircraft, peak_factor: float, noise: object) -> str:
    f = LOOP_FLIGHT
    band = f.multisine_band_hz
    lines = [
        "## The paper's loop: identification from a synthetic flight test",
        "",
        "The paper (COB-2021-1010, §5.2-6) holds the wind-tunnel values fixed and lets flight-"
        "test system identification estimate the rest, above all C_m_q. gffsim rehearses that "
        "step on a flight whose answer is known: the GFF with derivatives that differ from "
        "Table 2 (the truth below) is trimmed at "
        f"{f.airspeed_mps:g} m/s and {f.altitude_m:g} m and flies a "
        f"{f.u3211_amplitude_deg:g} deg 3-2-1-1 (unit {f.u3211_unit_s:g} s) from "
        f"{f.u3211_start_s:g} s and an optimised multisine ({band[0]:g}-{band[1]:g} Hz, "
        f"{f.multisine_amplitude_deg:g} deg, relative peak factor {peak_factor:.3f}) from "
        f"{f.multisine_start_s:g} s, {f.duration_s:g} s in all at "
        f"{f.rate_hz:g} Hz. The sensors add white noise (airspeed 0.2 m/s, alpha 0.2 deg, "
        "theta 0.1 deg, pitch rate 0.3 deg/s). Output-error maximum likelihood estimates the "
        f"{_COUNT_WORDS.get(len(cases[0].truth), str(len(cases[0].truth)))} coefficients "
        f"below and the initial state, with {_held_text(aircraft)}, the others at theirs.",
        "",
        "The standard errors are corrected for colored residuals (SIDPAC m_colores); the "
        "Cramer-Rao bounds assume white residuals. Each error below is measured in the larger "
        "of the two: summed over all lags, the correlation of a zero-mean residual nearly "
        "cancels, so the colored error of a bias-like coefficient (C_L0, C_m0) can come out "
        "far too small.",
        "",
    ]
    for case in cases:
        fit = case.fit
        result = fit.result
        estimates = result.parameters
        state = "converged" if result.converged else "did NOT converge"
        lines += [
            f"### {case.label.capitalize()}",
            "",
            f"The fit {state} in {result.iterations} iterations.",
            "",
            "| coefficient | Table 2 (prior) | truth | identified | std error | Cramer-Rao | "
            "(identified - truth) / larger error |",
            "|---|---|---|---|---|---|---|",
        ]
        for name, true_value in case.truth.items():
            e = estimates[name]
            prior = fit.prior[name]
            z = (e.value - true_value) / _sigma(e)
            lines.append(
                f"| {name} | {prior:.5g} | {true_value:.5g} | {e.value:.5g} | "
                f"{e.std_error:.2g} | {e.std_error_white:.2g} | {z:+.2f} |"
            )
        lines.append("")
    still, windy = cases
    worst_still = _worst(still)
    worst_windy = _worst(windy)
    lines += [
        f"In still air the largest error is {worst_still[1]:.1f} standard errors "
        f"({worst_still[0]}). In light turbulence it is {worst_windy[1]:.1f} ({worst_windy[0]}): "
        "the gusts move the aircraft, the model knows nothing of them, and output error puts "
        "their effect into the coefficients (Klein & Morelli ch. 6). Fly the identification "
        "manoeuvres in calm air, or treat the estimates from turbulent air with that margin.",
        "",
        f"![The paper's loop: the fit of the still-air flight]({FIGURE})",
        "",
    ]
    return "\n".join(lines)


def _sigma(estimate: object) -> float:
    """The larger of the colored-residual and the Cramer-Rao standard error."""
    return max(estimate.std_error, estimate.std_error_white)  # type: ignore[attr-defined]


def _worst(case: LoopCase) -> tuple[str, float]:
    estimates = case.fit.result.parameters
    sizes = {n: abs(estimates[n].value - v) / _sigma(estimates[n]) for n, v in case.truth.items()}
    name = max(sizes, key=sizes.__getitem__)
    return name, sizes[name]
