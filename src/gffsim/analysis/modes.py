"""Longitudinal modes of a linear model: eigen-analysis, classification and classical estimates.

Each eigenvalue is classified by what its mode moves, not by where it falls in the list: the
participation factor p_ki = |r_ki l_ik| (right eigenvector r, left eigenvector l = rows of the
inverse of R) measures how much state k takes part in mode i, independently of the units of the
states (Pérez-Arriaga, Verghese & Schweppe, IEEE Trans. PAS-101, 1982). The two roots with the
most alpha + pitch-rate participation form the short period; the two with the most airspeed +
theta participation form the phugoid; altitude forms the neutral height mode. A mode may be a
complex pair (oscillatory) or two real roots (overdamped).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gffsim.aero import aero_coefficients
from gffsim.analysis.linearize import LinearModel
from gffsim.atmosphere import GRAVITY_MPS2
from gffsim.errors import InputError, NoSolutionError
from gffsim.markdown import markdown_table

__all__ = ["ModalAnalysis", "Mode", "modal_analysis", "mode_from_roots"]

_SHORT_PERIOD = ("alpha_rad", "pitch_rate_radps")
_PHUGOID = ("airspeed_mps", "theta_rad")
_NEUTRAL = ("altitude_m",)
LN2 = math.log(2.0)


@dataclass(frozen=True)
class Mode:
    """One mode: a complex pair of roots, or one or two real roots.

    Attributes
    ----------
    name
        ``"short period"``, ``"phugoid"``, ``"height"``, ...
    roots
        Its eigenvalues [1/s].
    wn_radps
        Natural frequency omega_n = sqrt(lambda1 lambda2) [rad/s] (|lambda| for one root);
        NaN (undefined) for two real roots of opposite sign, whose product is negative: such
        a mode has no natural frequency, one root diverges (see ``time_to_double_s``).
    zeta
        Damping ratio -(lambda1 + lambda2) / (2 omega_n) [-]; above 1 for two real roots;
        NaN (undefined) when omega_n is 0 or undefined.
    period_s
        Damped period 2 pi / omega_d [s]; ``inf`` when not oscillatory.
    time_to_half_s
        Time for the slowest part of the mode to halve, ln 2 / |sigma| [s]; ``inf`` if it
        does not decay.
    time_to_double_s
        Time for an unstable mode to double, ln 2 / sigma [s]; ``inf`` if it is stable.
    participation
        Share of each state in the mode (participation factors, summing to 1).
    """

    name: str
    roots: tuple[complex, ...]
    wn_radps: float
    zeta: float
    period_s: float
    time_to_half_s: float
    time_to_double_s: float
    participation: dict[str, float]

    @property
    def oscillatory(self) -> bool:
        """True for a complex pair."""
        return math.isfinite(self.period_s)

    @property
    def divergent(self) -> bool:
        """True when a root has a positive real part (the mode grows; see time to double)."""
        return math.isfinite(self.time_to_double_s)

    def summary_row(self) -> tuple[str, str, str, str, str]:
        """``(name, wn [rad/s], zeta, period [s], time to half or double [s])`` as text."""

        def time(value: float) -> str:
            return f"{value:.2f}" if math.isfinite(value) else "-"

        if math.isfinite(self.time_to_half_s):
            settle = time(self.time_to_half_s)
        elif math.isfinite(self.time_to_double_s):
            settle = f"doubles in {time(self.time_to_double_s)}"
        else:
            settle = "-"
        wn = f"{self.wn_radps:.4f}" if math.isfinite(self.wn_radps) else "-"
        zeta = f"{self.zeta:.4f}" if math.isfinite(self.zeta) else "-"
        return (self.name, wn, zeta, time(self.period_s), settle)

    def __repr__(self) -> str:
        """One line: frequency, damping, period and time to half (no participation table)."""
        _, wn, zeta, period, settle = self.summary_row()
        if settle.startswith("doubles in "):
            settle = f"time to double {settle.removeprefix('doubles in ')}"
        else:
            settle = f"time to half {settle}"
        return f"Mode({self.name}: wn {wn} rad/s, zeta {zeta}, period {period} s, {settle} s)"

    def as_dict(self) -> dict[str, object]:
        """JSON-ready summary; infinite times and undefined (NaN) values become None."""

        def finite(value: float) -> float | None:
            return value if math.isfinite(value) else None

        return {
            "wn_radps": finite(self.wn_radps),
            "zeta": finite(self.zeta),
            "period_s": finite(self.period_s),
            "time_to_half_s": finite(self.time_to_half_s),
            "time_to_double_s": finite(self.time_to_double_s),
            "oscillatory": self.oscillatory,
            "divergent": self.divergent,
            "roots": [[r.real, r.imag] for r in self.roots],
        }


def mode_from_roots(
    name: str, roots: tuple[complex, ...], participation: dict[str, float] | None = None
) -> Mode:
    """Frequency, damping, period and times to half or double of one or two roots.

    Parameters
    ----------
    name
        Name of the mode.
    roots
        One real root, a complex-conjugate pair, or two real roots [1/s].
    participation
        Participation of each state, if known.

    Returns
    -------
    Mode
    """
    if len(roots) not in (1, 2):
        raise InputError(f"a mode has one or two roots, not {len(roots)}")
    if len(roots) == 2:
        # omega_n^2 = lambda1 lambda2 (the constant term of s^2 + 2 zeta omega_n s + omega_n^2):
        # negative for real roots of opposite sign, where omega_n is not real (undefined, NaN);
        # exactly 0 for a root at 0 (omega_n = 0)
        product = (roots[0] * roots[1]).real
        wn = math.sqrt(product) + 0.0 if product >= 0 else math.nan  # + 0.0: never -0
        zeta = -(roots[0] + roots[1]).real / (2 * wn) if wn > 0 else math.nan
    else:
        wn, zeta = abs(roots[0]), (1.0 if roots[0].real < 0 else -1.0)
    damped = max(abs(r.imag) for r in roots)
    period = 2 * math.pi / damped if damped > 1e-12 else math.inf
    sigma_slowest = max(r.real for r in roots)  # the root that lasts longest
    return Mode(
        name=name,
        roots=tuple(complex(r) for r in roots),
        wn_radps=float(wn),
        zeta=float(zeta),
        period_s=period,
        time_to_half_s=LN2 / -sigma_slowest if sigma_slowest < 0 else math.inf,
        time_to_double_s=LN2 / sigma_slowest if sigma_slowest > 0 else math.inf,
        participation=participation or {},
    )


@dataclass(frozen=True)
class ModalAnalysis:
    """Modes of a linear longitudinal model, with the classical approximations beside them.

    Attributes
    ----------
    model
        The linear model analysed.
    eigenvalues
        All eigenvalues of A [1/s].
    eigenvectors
        Right eigenvectors (columns), in the state units of the model.
    participation
        Participation factors, shape (states, modes), each column summing to 1.
    short_period, phugoid
        The two oscillatory (or overdamped) longitudinal modes.
    others
        The remaining roots (the neutral height mode).
    short_period_two_state
        The two-state (alpha, q) short-period approximation.
    phugoid_reduced
        The phugoid with alpha and q quasi-steady (residualized model).
    phugoid_lanchester
        Lanchester's phugoid: omega_n = sqrt(2) g / V, zeta = C_D / (sqrt(2) C_L).
    """

    model: LinearModel
    eigenvalues: NDArray[np.complex128]
    eigenvectors: NDArray[np.complex128]
    participation: NDArray[np.float64]
    short_period: Mode
    phugoid: Mode
    others: tuple[Mode, ...]
    short_period_two_state: Mode
    phugoid_reduced: Mode
    phugoid_lanchester: Mode

    def summary_rows(self) -> tuple[tuple[str, ...], list[tuple[str, ...]]]:
        """Exact modes beside their classical approximations, as display rows.

        The command line's modes table, the ``gffsim paper`` report, :meth:`__repr__` and the
        Jupyter table all show these rows.

        Returns
        -------
        tuple
            Headers and rows of text (wn [rad/s], zeta, period [s], time to half [s], or
            "doubles in" the time to double of a divergent mode). An undefined value (the
            omega_n of two real roots of opposite sign, the zeta of a root at 0) is "-".
        """
        headers: tuple[str, ...] = (
            "mode",
            "wn [rad/s]",
            "zeta [-]",
            "period [s]",
            "time to half (or double) [s]",
        )
        rows: list[tuple[str, ...]] = []
        for label, mode in (
            ("short period (exact)", self.short_period),
            ("short period, two-state (alpha, q)", self.short_period_two_state),
            ("phugoid (exact)", self.phugoid),
            ("phugoid, alpha and q quasi-steady", self.phugoid_reduced),
            ("phugoid, Lanchester", self.phugoid_lanchester),
        ):
            rows.append((label, *mode.summary_row()[1:]))
        return headers, rows

    def __repr__(self) -> str:
        """One screen: the rows of :meth:`summary_rows`, not the eigenvectors."""
        headers, rows = self.summary_rows()
        widths = [max(len(str(r[i])) for r in (headers, *rows)) for i in range(len(headers))]
        lines = [f"ModalAnalysis of {self._about()}:"]
        for r in (headers, *rows):
            cells = (f"{c:<{w}}" for c, w in zip(r, widths, strict=True))
            lines.append(("  " + "  ".join(cells)).rstrip())
        return "\n".join(lines)

    def _repr_markdown_(self) -> str:
        """:meth:`summary_rows` as a Markdown table (Jupyter)."""
        headers, rows = self.summary_rows()
        return markdown_table(headers, rows, title=f"Modes of {self._about()}")

    def _about(self) -> str:
        trim = self.model.trim
        if trim is None:
            return "a linear model"
        return f"{trim.aircraft.name} at {trim.airspeed_mps:.4g} m/s, {trim.altitude_m:.4g} m"

    def comparison(self) -> list[tuple[str, Mode, Mode]]:
        """(label, exact mode, approximation) rows for a side-by-side table."""
        return [
            ("short period, two-state (alpha, q)", self.short_period, self.short_period_two_state),
            ("phugoid, alpha and q quasi-steady", self.phugoid, self.phugoid_reduced),
            ("phugoid, Lanchester", self.phugoid, self.phugoid_lanchester),
        ]


def _participation(vectors: NDArray[np.complex128]) -> NDArray[np.float64]:
    left = np.linalg.inv(vectors)  # rows are left eigenvectors, normalised so l_i r_i = 1
    p = np.abs(vectors * left.T)
    return p / p.sum(axis=0, keepdims=True)


def _split_pairs(
    eigenvalues: NDArray[np.complex128], indices: list[int], lean: NDArray[np.float64]
) -> tuple[list[int] | None, list[int] | None]:
    """The four longitudinal roots as a short period and a phugoid of two roots each.

    A complex root goes with its conjugate; two real roots may make a mode (an aperiodic short
    period, as a statically unstable aircraft has). Of the splits that keep every complex pair
    together, the short period is the one that leans most to alpha and q (``lean``, the
    short-period share of a root's participation less its phugoid share).
    """
    units: list[list[int]] = []
    for i in indices:
        if any(i in unit for unit in units):
            continue
        root = eigenvalues[i]
        if root.imag == 0:
            units.append([i])
            continue
        partner = [
            j
            for j in indices
            if j != i and abs(eigenvalues[j] - np.conj(root)) <= 1e-9 * (1 + abs(root))
        ]
        if not partner:
            return None, None
        units.append([i, partner[0]])
    best: tuple[float, list[int]] | None = None
    for size in (1, 2):
        for chosen in itertools.combinations(units, size):
            roots = [i for unit in chosen for i in unit]
            if len(roots) == 2 and (best is None or lean[roots].sum() > best[0]):
                best = (float(lean[roots].sum()), roots)
    if best is None:
        return None, None
    short = best[1]
    return short, [i for i in indices if i not in short]


def _lanchester(model: LinearModel) -> Mode:
    """Lanchester's phugoid (e.g. Etkin & Reid, *Dynamics of Flight*, 3rd ed., §6.3)."""
    trim = model.trim
    if trim is None:
        raise InputError("Lanchester's phugoid needs the trim the model was linearized about")
    c = aero_coefficients(trim.alpha_rad, 0.0, trim.airspeed_mps, trim.elevator_rad, trim.aircraft)
    wn = math.sqrt(2.0) * GRAVITY_MPS2 / trim.airspeed_mps
    zeta = float(c.drag) / (math.sqrt(2.0) * float(c.lift))
    sigma, damped = -zeta * wn, wn * math.sqrt(max(1 - zeta**2, 0.0))
    return mode_from_roots(
        "phugoid (Lanchester)", (complex(sigma, damped), complex(sigma, -damped))
    )


def modal_analysis(model: LinearModel) -> ModalAnalysis:
    """Eigenvalues, eigenvectors and named modes of a longitudinal linear model.

    Parameters
    ----------
    model
        A linear model with (at least) the states airspeed, alpha, theta and pitch rate, e.g.
        from :func:`gffsim.analysis.linearize.linearize`.

    Returns
    -------
    ModalAnalysis
        The distance state feeds nothing back (its root is exactly zero and would make A
        defective together with the height mode), so it is truncated before the analysis;
        ``model`` in the result is the model analysed.

    Raises
    ------
    NoSolutionError
        If A is not finite, is defective, or its roots do not split into a short period and a
        phugoid.
    """
    if "distance_m" in model.state_names:
        model = model.truncate([s for s in model.state_names if s != "distance_m"])
    if not np.all(np.isfinite(model.A)):
        raise NoSolutionError("the linear model's A matrix is not finite; it has no modes")
    eigenvalues, vectors = np.linalg.eig(model.A)
    try:
        participation = _participation(vectors)
    except np.linalg.LinAlgError:
        raise NoSolutionError(
            "the modes are not separable: A has repeated roots without independent "
            "eigenvectors (a defective matrix), so participation factors do not exist"
        ) from None
    names = model.state_names
    share = {
        group: participation[[names.index(s) for s in states if s in names]].sum(axis=0)
        for group, states in (("sp", _SHORT_PERIOD), ("ph", _PHUGOID), ("neutral", _NEUTRAL))
    }
    # the height mode: the one root that moves altitude most (none without an altitude state)
    neutral = [int(np.argmax(share["neutral"]))] if "altitude_m" in names else []
    longitudinal = [i for i in range(eigenvalues.size) if i not in neutral]
    if len(longitudinal) != 4:
        raise NoSolutionError(
            f"expected four short-period and phugoid roots, found {len(longitudinal)}"
        )
    short, slow = _split_pairs(eigenvalues, longitudinal, share["sp"] - share["ph"])
    if short is None or slow is None:
        raise NoSolutionError(
            "the short-period and phugoid roots could not be separated: a complex pair "
            "is split between them"
        )

    def mode(name: str, indices: list[int]) -> Mode:
        columns = participation[:, indices].sum(axis=1) / len(indices)
        parts = {s: float(v) for s, v in zip(names, columns, strict=True)}
        return mode_from_roots(name, tuple(complex(eigenvalues[i]) for i in indices), parts)

    others = tuple(mode("height", [i]) for i in neutral)  # one real root, or none
    sp_model = model.short_period()
    ph_model = model.phugoid()
    return ModalAnalysis(
        model=model,
        eigenvalues=eigenvalues,
        eigenvectors=vectors,
        participation=participation,
        short_period=mode("short period", short),
        phugoid=mode("phugoid", slow),
        others=others,
        short_period_two_state=mode_from_roots(
            "short period (two-state)", tuple(complex(r) for r in sp_model.eigenvalues)
        ),
        phugoid_reduced=mode_from_roots(
            "phugoid (alpha, q quasi-steady)", tuple(complex(r) for r in ph_model.eigenvalues)
        ),
        phugoid_lanchester=_lanchester(model),
    )
