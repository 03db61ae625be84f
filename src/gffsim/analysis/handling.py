"""Longitudinal handling qualities per MIL-F-8785C, with Froude-scaled full-scale equivalents.

Criteria (MIL-F-8785C, 5 Nov 1980):

- short-period damping ratio, §3.2.2.1.2 and Table IV;
- short-period frequency, §3.2.2.1.1 and Figures 1-3, as the Control Anticipation Parameter
  CAP = omega_sp^2 / (n/alpha) (the figures' sloped boundaries are lines of constant CAP), with
  the frequency floors of Figure 1 (Category A) and the frequency and n/alpha floors of
  Figure 3 (Category C; read off the figure, not printed on it);
- one rule for Level 3 in every category and class: the floors bound Levels 1 and 2 only, and
  Level 3 is bounded by the lower CAP line of Level 2 alone. Figures 1-3 draw the frequency and
  n/alpha floors for Levels 1 and 2; for Level 3 they give the CAP line only (Figure 1's Level 3
  boundary is the CAP 0.16 line continued below 0.6 rad/s, as in the MIL-STD-1797A Appendix A
  version of the figure, §4.2.1.2). Before, Category C Classes I, II-C and IV kept a 0.6 rad/s
  floor at Level 3 while Category A and Classes II-L and III did not;
- phugoid stability, §3.2.1.2: Level 1 zeta_p >= 0.04, Level 2 zeta_p >= 0, Level 3
  T2 >= 55 s. A phugoid with no damping ratio (two real roots, one of them at 0 or of opposite
  sign) is judged by whether it grows: Level 2 if no root grows (neutral, as zeta_p = 0), else
  by its time to double;
- a divergent short period (a root with a positive real part: a statically unstable airframe
  without augmentation gives two real roots of opposite sign) meets no level: Table IV's
  Level 3 bound is zeta_sp >= 0.15 for a decaying oscillation, and such a mode has a negative
  damping ratio or none, and no natural frequency (omega_sp^2 = lambda1 lambda2 < 0), hence no
  CAP. Every short-period level is then 4 (worse than Level 3); omega_sp and CAP are undefined
  (NaN inside, "-" in tables, null in JSON) and the time to double is reported instead.

MIL-HDBK-1797 (MIL-STD-1797A Appendix A, §4.2.1.1 and §4.2.1.2) keeps these boundaries as
guidance for Categories A and B but takes n/alpha from the pitch-attitude numerator time constant,
n/alpha = (V/g)(1/T_theta2), which here includes the thrust term; both CAPs are reported and
levelled against the same lines (``cap_theta2``; the 8785C form sets the short-period level).
Its further criteria (CAP against zeta boxes, omega_sp T_theta2, bandwidth) are not evaluated.

MIL-F-8785C defines Levels 1 to 3 only; a level of 4 here means "worse than Level 3" (outside
every Level 3 boundary), see :data:`LEVEL_4_MEANING`.

Subscale similarity (Froude): a model at length scale n flown at the same air density as the
full-scale aircraft has times scaled by sqrt(n) and frequencies by 1/sqrt(n); damping ratios and
n/alpha are unchanged. So the full-scale equivalents are omega_full = omega_sub sqrt(n),
CAP_full = n CAP_sub and T2_full = T2_sub / sqrt(n). This holds only if the model is dynamically
similar (mass n^3 and inertia n^5 of the full-scale values) and Reynolds and Mach effects are
ignored.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Literal

from gffsim.aero import coefficient_slopes
from gffsim.analysis.modes import ModalAnalysis
from gffsim.atmosphere import GRAVITY_MPS2, isa
from gffsim.errors import InputError
from gffsim.markdown import markdown_table
from gffsim.trim import TrimResult

__all__ = [
    "CAP_LIMITS",
    "CATEGORIES",
    "LEVEL_4_MEANING",
    "PHUGOID_LEVEL3_MIN_T2_S",
    "SHORT_PERIOD_DAMPING_LIMITS",
    "CategoryLevels",
    "HandlingQualities",
    "LongitudinalMetrics",
    "cap_level",
    "handling_qualities",
    "phugoid_level",
    "short_period_damping_level",
    "short_period_floor_level",
]

Category = Literal["A", "B", "C"]
AircraftClass = Literal["I", "II-C", "II-L", "III", "IV"]
CATEGORIES: tuple[Category, ...] = ("A", "B", "C")
INF = math.inf

# MIL-F-8785C Table IV: (min, max) damping ratio for Levels 1, 2, 3
SHORT_PERIOD_DAMPING_LIMITS: dict[str, tuple[tuple[float, float], ...]] = {
    "A": ((0.35, 1.30), (0.25, 2.00), (0.15, INF)),
    "B": ((0.30, 2.00), (0.20, 2.00), (0.15, INF)),
    "C": ((0.35, 1.30), (0.25, 2.00), (0.15, INF)),
}
# MIL-F-8785C Figures 1-3: (min, max) CAP [1/(g s^2)] for Levels 1, 2, 3
CAP_LIMITS: dict[str, tuple[tuple[float, float], ...]] = {
    "A": ((0.28, 3.6), (0.16, 10.0), (0.16, INF)),
    "B": ((0.085, 3.6), (0.038, 10.0), (0.038, INF)),
    "C": ((0.16, 3.6), (0.096, 10.0), (0.096, INF)),
}
# Floors of Figures 1 and 3 for Levels 1, 2, 3: (omega_sp [rad/s], n/alpha [g/rad]). Level 3
# has none in any category or class: its only short-period frequency bound is the CAP line.
_FLOORS: dict[tuple[str, str], tuple[tuple[float, float], ...]] = {
    ("A", "all"): ((1.0, 0.0), (0.6, 0.0), (0.0, 0.0)),
    ("B", "all"): ((0.0, 0.0), (0.0, 0.0), (0.0, 0.0)),
    ("C", "I, II-C, IV"): ((0.87, 2.7), (0.6, 1.7), (0.0, 0.0)),  # read off Fig 3, +-0.02
    ("C", "II-L, III"): ((0.7, 2.0), (0.4, 1.0), (0.0, 0.0)),
}
LEVEL_4_MEANING = (
    "4 = worse than Level 3 (outside every Level 3 boundary); MIL-F-8785C has no Level 4"
)
PHUGOID_LEVEL1_MIN_ZETA = 0.04
PHUGOID_LEVEL2_MIN_ZETA = 0.0
PHUGOID_LEVEL3_MIN_T2_S = 55.0


def _defined(value: float) -> bool:
    """False for NaN: a quantity the mode does not have (no natural frequency, no damping)."""
    return not math.isnan(value)


def _check_category(category: str) -> None:
    if category not in CATEGORIES:
        raise InputError(f"flight phase category {category!r} must be one of A, B, C")


def _level(value: float, limits: tuple[tuple[float, float], ...]) -> int:
    """The best level whose (inclusive) range holds the value; 4 when none does."""
    for level, (low, high) in enumerate(limits, start=1):
        if low <= value <= high:
            return level
    return 4


def short_period_damping_level(zeta: float, category: str) -> int:
    """Level of a short-period damping ratio, MIL-F-8785C Table IV.

    Parameters
    ----------
    zeta
        Short-period damping ratio [-].
    category
        Flight phase category ``"A"``, ``"B"`` or ``"C"``.

    Returns
    -------
    int
        1, 2 or 3; 4 for worse than Level 3, and for an undefined (NaN) damping ratio.
    """
    _check_category(category)
    if not _defined(zeta):
        return 4  # no damping ratio: no Table IV range holds it
    return _level(zeta, SHORT_PERIOD_DAMPING_LIMITS[category])


def cap_level(cap: float, category: str) -> int:
    """Level of a Control Anticipation Parameter, MIL-F-8785C Figures 1-3.

    Parameters
    ----------
    cap
        omega_sp^2 / (n/alpha) [1/(g s^2)].
    category
        Flight phase category ``"A"``, ``"B"`` or ``"C"``.

    Returns
    -------
    int
        1, 2 or 3; 4 for worse than Level 3, and for an undefined (NaN) CAP (a short period
        with no natural frequency).
    """
    _check_category(category)
    if not _defined(cap):
        return 4
    return _level(cap, CAP_LIMITS[category])


def short_period_floor_level(
    wn_radps: float, n_alpha_g_per_rad: float, category: str, aircraft_class: str = "IV"
) -> int:
    """Level allowed by the frequency and n/alpha floors of MIL-F-8785C Figures 1 and 3.

    The floors bound Levels 1 and 2; Level 3 has none (module docstring), so a frequency below
    the Level 2 floor is Level 3 here and the CAP line (:func:`cap_level`) decides whether it is
    worse.

    Parameters
    ----------
    wn_radps
        Short-period natural frequency [rad/s].
    n_alpha_g_per_rad
        Load factor per angle of attack n/alpha [g/rad].
    category
        Flight phase category ``"A"``, ``"B"`` or ``"C"``.
    aircraft_class
        Airplane class I, II-C, II-L, III or IV (it matters for Category C only).

    Returns
    -------
    int
        1, 2 or 3 (4 only for a negative or undefined (NaN) frequency, or a negative n/alpha).
    """
    _check_category(category)
    if not (_defined(wn_radps) and _defined(n_alpha_g_per_rad)):
        return 4
    if aircraft_class not in ("I", "II-C", "II-L", "III", "IV"):
        raise InputError(f"airplane class {aircraft_class!r} must be I, II-C, II-L, III or IV")
    group = (
        "all"
        if category != "C"
        else ("II-L, III" if aircraft_class in ("II-L", "III") else "I, II-C, IV")
    )
    for level, (omega_min, n_alpha_min) in enumerate(_FLOORS[(category, group)], start=1):
        if wn_radps >= omega_min and n_alpha_g_per_rad >= n_alpha_min:
            return level
    return 4


def phugoid_level(zeta: float, time_to_double_s: float = INF) -> int:
    """Level of the phugoid, MIL-F-8785C §3.2.1.2.

    Parameters
    ----------
    zeta
        Phugoid damping ratio [-] (above 1 for an overdamped pair); NaN when it has none (two
        real roots, one at 0 or of opposite sign).
    time_to_double_s
        Time to double amplitude of a divergent phugoid [s]; ``inf`` when it does not diverge.

    Returns
    -------
    int
        1 (zeta >= 0.04), 2 (zeta >= 0), 3 (T2 >= 55 s), or 4. Without a damping ratio: 2 if
        it does not diverge (neutral, as zeta = 0), else 3 or 4 by its time to double.
    """
    if not _defined(zeta):
        if math.isinf(time_to_double_s):
            return 2
        return 3 if time_to_double_s >= PHUGOID_LEVEL3_MIN_T2_S else 4
    if zeta >= PHUGOID_LEVEL1_MIN_ZETA:
        return 1
    if zeta >= PHUGOID_LEVEL2_MIN_ZETA:
        return 2
    return 3 if time_to_double_s >= PHUGOID_LEVEL3_MIN_T2_S else 4


@dataclass(frozen=True)
class LongitudinalMetrics:
    """The numbers the criteria judge, at one scale.

    Attributes
    ----------
    short_period_wn_radps
        omega_sp [rad/s]; NaN (undefined) for a divergent short period of two real roots of
        opposite sign.
    short_period_zeta
        zeta_sp [-]; NaN when undefined.
    n_alpha_g_per_rad
        n/alpha = q S C_L_alpha / W [g/rad] (MIL-F-8785C form).
    cap_per_g_s2
        CAP = omega_sp^2 / (n/alpha) [1/(g s^2)]; NaN when omega_sp is undefined.
    n_alpha_theta2_g_per_rad
        n/alpha = (V/g)(1/T_theta2) [g/rad] (MIL-HDBK-1797 form).
    cap_theta2_per_g_s2
        CAP with the MIL-HDBK-1797 n/alpha [1/(g s^2)].
    phugoid_wn_radps
        omega_p [rad/s].
    phugoid_zeta
        zeta_p [-].
    phugoid_time_to_double_s
        T2 of the phugoid [s]; ``inf`` when it does not diverge.
    short_period_time_to_double_s
        T2 of the short period [s]; ``inf`` when it does not diverge. A finite value makes
        every short-period level 4 (a divergent short period meets no level).
    """

    short_period_wn_radps: float
    short_period_zeta: float
    n_alpha_g_per_rad: float
    cap_per_g_s2: float
    n_alpha_theta2_g_per_rad: float
    cap_theta2_per_g_s2: float
    phugoid_wn_radps: float
    phugoid_zeta: float
    phugoid_time_to_double_s: float
    short_period_time_to_double_s: float = INF

    def at_full_scale(self, scale: float) -> LongitudinalMetrics:
        """Froude-scaled full-scale equivalents for a model at length scale ``scale``.

        Parameters
        ----------
        scale
            Length scale n of the model (0.14 for the 14 % GFF) [-].
        """
        root = math.sqrt(scale)
        return LongitudinalMetrics(
            short_period_wn_radps=self.short_period_wn_radps * root,
            short_period_zeta=self.short_period_zeta,
            n_alpha_g_per_rad=self.n_alpha_g_per_rad,
            cap_per_g_s2=self.cap_per_g_s2 * scale,
            n_alpha_theta2_g_per_rad=self.n_alpha_theta2_g_per_rad,
            cap_theta2_per_g_s2=self.cap_theta2_per_g_s2 * scale,
            phugoid_wn_radps=self.phugoid_wn_radps * root,
            phugoid_zeta=self.phugoid_zeta,
            phugoid_time_to_double_s=self.phugoid_time_to_double_s / root,
            short_period_time_to_double_s=self.short_period_time_to_double_s / root,
        )


@dataclass(frozen=True)
class CategoryLevels:
    """Levels in one flight phase category.

    Attributes
    ----------
    category
        ``"A"``, ``"B"`` or ``"C"``.
    short_period_damping
        Level by Table IV.
    cap
        Level by the CAP lines of Figures 1-3.
    cap_theta2
        Level of the MIL-HDBK-1797 CAP (n/alpha from T_theta2) against the same lines.
    frequency_floor
        Level by the frequency and n/alpha floors of Figures 1 and 3.
    short_period
        The worst of the three: the short-period level.
    phugoid
        Level by §3.2.1.2.
    """

    category: str
    short_period_damping: int
    cap: int
    cap_theta2: int
    frequency_floor: int
    short_period: int
    phugoid: int


def _levels(metrics: LongitudinalMetrics, aircraft_class: str) -> dict[str, CategoryLevels]:
    result: dict[str, CategoryLevels] = {}
    # a divergent short period meets no level (module docstring): 4, said explicitly rather
    # than left to what NaN comparisons happen to give
    divergent = math.isfinite(metrics.short_period_time_to_double_s)
    for category in CATEGORIES:
        damping = short_period_damping_level(metrics.short_period_zeta, category)
        cap = cap_level(metrics.cap_per_g_s2, category)
        cap_theta2 = cap_level(metrics.cap_theta2_per_g_s2, category)
        floor = short_period_floor_level(
            metrics.short_period_wn_radps, metrics.n_alpha_g_per_rad, category, aircraft_class
        )
        if divergent:  # a negative zeta_sp, or none (then omega_sp, CAP and floors are 4 too)
            damping = 4
        result[category] = CategoryLevels(
            category=category,
            short_period_damping=damping,
            cap=cap,
            cap_theta2=cap_theta2,
            frequency_floor=floor,
            short_period=max(damping, cap, floor),
            phugoid=phugoid_level(metrics.phugoid_zeta, metrics.phugoid_time_to_double_s),
        )
    return result


@dataclass(frozen=True)
class HandlingQualities:
    """Handling-qualities levels of the subscale aircraft and of its full-scale equivalent.

    Attributes
    ----------
    subscale
        Metrics of the aircraft as modelled.
    subscale_levels
        Levels per category for the aircraft as modelled.
    scale
        Length scale n used for the full-scale equivalent, or None.
    full_scale
        Froude-scaled metrics, or None without a scale.
    full_scale_levels
        Levels per category of the full-scale equivalent (empty without a scale).
    aircraft_class
        MIL-F-8785C airplane class used for the Category C floors.
    similarity
        The similarity assumption behind the full-scale values, in words.
    """

    subscale: LongitudinalMetrics
    subscale_levels: dict[str, CategoryLevels]
    scale: float | None
    full_scale: LongitudinalMetrics | None
    full_scale_levels: dict[str, CategoryLevels]
    aircraft_class: str
    similarity: str

    def __repr__(self) -> str:
        """One screen: the short-period and phugoid levels per category, at each scale."""

        def levels(by_category: dict[str, CategoryLevels]) -> str:
            return ", ".join(
                f"{c}: sp {v.short_period} ph {v.phugoid}" for c, v in by_category.items()
            )

        def number(value: float, spec: str) -> str:  # undefined: a dash, never "nan"
            return format(value, spec) if math.isfinite(value) else "-"

        m = self.subscale
        text = (
            f"HandlingQualities(MIL-F-8785C class {self.aircraft_class}; wn_sp "
            f"{number(m.short_period_wn_radps, '.4g')} rad/s, zeta_sp "
            f"{number(m.short_period_zeta, '.3g')}, CAP {number(m.cap_per_g_s2, '.3g')} "
            f"1/(g s^2); levels {levels(self.subscale_levels)}"
        )
        if self.full_scale is not None:
            text += f"; full scale (n = {self.scale:g}): {levels(self.full_scale_levels)}"
        return text + "; 4 = worse than Level 3)"

    def _scales(self) -> list[tuple[str, LongitudinalMetrics, dict[str, CategoryLevels]]]:
        scales = [
            (
                "subscale" if self.full_scale is not None else "as modelled",
                self.subscale,
                dict(self.subscale_levels),
            )
        ]
        if self.full_scale is not None:
            label = f"full scale (n={self.scale:g})"
            scales.append((label, self.full_scale, dict(self.full_scale_levels)))
        return scales

    def metric_rows(self) -> tuple[tuple[str, ...], list[tuple[str, ...]]]:
        """The numbers the criteria judge, subscale and full-scale equivalent, as display rows.

        Returns
        -------
        tuple
            Headers and rows of text (wn_sp [rad/s], zeta_sp, n/alpha [g/rad],
            CAP [1/(g s^2)], zeta_p).
        """
        headers: tuple[str, ...] = (
            "",
            "wn_sp [rad/s]",
            "zeta_sp",
            "n/alpha [g/rad]",
            "CAP [1/(g s^2)]",
            "zeta_p",
        )

        def number(value: float, digits: int) -> str:  # undefined (a zero root): a dash
            return f"{value:.{digits}f}" if math.isfinite(value) else "-"

        rows: list[tuple[str, ...]] = [
            (
                label,
                number(m.short_period_wn_radps, 3),
                number(m.short_period_zeta, 3),
                number(m.n_alpha_g_per_rad, 2),
                number(m.cap_per_g_s2, 4),
                number(m.phugoid_zeta, 3),
            )
            for label, m, _ in self._scales()
        ]
        return headers, rows

    def metric_note(self) -> str:
        """What the metrics table cannot show: a divergent mode's time to double, in words.

        Returns
        -------
        str
            "" when neither mode diverges.
        """
        notes = []
        for label, m, _ in self._scales():
            if math.isfinite(m.short_period_time_to_double_s):
                notes.append(
                    f"{label}: the short period diverges (doubles in "
                    f"{m.short_period_time_to_double_s:.3g} s), so it meets no MIL-F-8785C level"
                )
            if math.isfinite(m.phugoid_time_to_double_s):
                notes.append(
                    f"{label}: the phugoid diverges (doubles in "
                    f"{m.phugoid_time_to_double_s:.3g} s; Level 3 needs at least "
                    f"{PHUGOID_LEVEL3_MIN_T2_S:g} s)"
                )
        if any("short period diverges" in n for n in notes):
            notes.append("'-': undefined (a divergent pair of real roots has no omega_n, no CAP)")
        return "; ".join(notes)

    def level_rows(self) -> tuple[tuple[str, ...], list[tuple[str, ...]]]:
        """MIL-F-8785C levels per flight phase category, as display rows.

        Returns
        -------
        tuple
            Headers and rows of text; a level of 4 is worse than Level 3
            (:data:`LEVEL_4_MEANING`).
        """
        headers: tuple[str, ...] = (
            "",
            "category",
            "zeta_sp",
            "CAP",
            "floors",
            "short period",
            "phugoid",
        )
        rows: list[tuple[str, ...]] = [
            (
                label,
                category,
                str(v.short_period_damping),
                str(v.cap),
                str(v.frequency_floor),
                str(v.short_period),
                str(v.phugoid),
            )
            for label, _, levels in self._scales()
            for category, v in levels.items()
        ]
        return headers, rows

    def _repr_markdown_(self) -> str:
        """The metrics and levels tables in Markdown (Jupyter)."""
        title = f"MIL-F-8785C levels (class {self.aircraft_class})"
        return (
            markdown_table(
                *self.metric_rows(), title="Handling-qualities metrics", note=self.metric_note()
            )
            + "\n\n"
            + markdown_table(*self.level_rows(), title=title, note=LEVEL_4_MEANING)
        )

    def as_dict(self) -> dict[str, object]:
        """JSON-ready nested dictionary (infinite times become None)."""

        def clean(value: object) -> object:
            if isinstance(value, float) and not math.isfinite(value):
                return None
            if isinstance(value, dict):
                return {k: clean(v) for k, v in value.items()}
            return value

        return clean(
            {
                "standard": "MIL-F-8785C",
                "levels": LEVEL_4_MEANING,
                "aircraft_class": self.aircraft_class,
                "subscale": asdict(self.subscale),
                "subscale_levels": {k: asdict(v) for k, v in self.subscale_levels.items()},
                "scale": self.scale,
                "full_scale": asdict(self.full_scale) if self.full_scale else None,
                "full_scale_levels": {k: asdict(v) for k, v in self.full_scale_levels.items()},
                "similarity": self.similarity,
            }
        )  # type: ignore[return-value]


SIMILARITY = (
    "Froude similarity at length scale n, same air density: frequencies x sqrt(n), "
    "CAP x n, times / sqrt(n); damping ratios and n/alpha unchanged. Valid only if mass and "
    "inertia are Froude-scaled (n^3, n^5) and Reynolds and Mach effects are ignored."
)


def handling_qualities(
    analysis: ModalAnalysis, *, scale: float | None = None, aircraft_class: str = "IV"
) -> HandlingQualities:
    """Judge the modes of a trimmed aircraft against MIL-F-8785C.

    Parameters
    ----------
    analysis
        From :func:`gffsim.analysis.modes.modal_analysis` of a model linearized about a trim.
    scale
        Length scale n of a subscale model (0.14 for the 14 % GFF); None for no full-scale
        equivalent.
    aircraft_class
        MIL-F-8785C airplane class (IV for a fighter).

    Returns
    -------
    HandlingQualities
    """
    trim = analysis.model.trim
    if trim is None:
        raise InputError("handling qualities need the trim the model was linearized about")
    if scale is not None and not (math.isfinite(scale) and 0 < scale <= 1):
        raise InputError(f"scale = {scale:g} must be in (0, 1]")
    aircraft = trim.aircraft
    rho = float(isa(trim.altitude_m).density_kgpm3)
    qs = 0.5 * rho * trim.airspeed_mps**2 * aircraft.wing_area_m2
    weight = aircraft.mass_kg * GRAVITY_MPS2
    n_alpha = qs * _lift_slope(trim) / weight  # MIL-F-8785C n/alpha [g/rad]
    alpha_row = analysis.model.index("alpha_rad")
    inverse_t_theta2 = -analysis.model.A[alpha_row, alpha_row]  # 1/T_theta2 [1/s]
    n_alpha_theta2 = trim.airspeed_mps / GRAVITY_MPS2 * inverse_t_theta2  # MIL-HDBK-1797 form
    sp, ph = analysis.short_period, analysis.phugoid
    metrics = LongitudinalMetrics(
        short_period_wn_radps=sp.wn_radps,
        short_period_zeta=sp.zeta,
        n_alpha_g_per_rad=n_alpha,
        cap_per_g_s2=sp.wn_radps**2 / n_alpha,
        n_alpha_theta2_g_per_rad=n_alpha_theta2,
        cap_theta2_per_g_s2=sp.wn_radps**2 / n_alpha_theta2,
        phugoid_wn_radps=ph.wn_radps,
        phugoid_zeta=ph.zeta,
        phugoid_time_to_double_s=ph.time_to_double_s,
        short_period_time_to_double_s=sp.time_to_double_s,
    )
    full = metrics.at_full_scale(scale) if scale is not None else None
    return HandlingQualities(
        subscale=metrics,
        subscale_levels=_levels(metrics, aircraft_class),
        scale=scale,
        full_scale=full,
        full_scale_levels=_levels(full, aircraft_class) if full else {},
        aircraft_class=aircraft_class,
        similarity=SIMILARITY if scale is not None else "",
    )


def _lift_slope(trim: TrimResult) -> float:
    """dC_L/dalpha at the trim [1/rad]: C_L_alpha (eq 18), or the lift table's local slope."""
    aircraft = trim.aircraft
    if aircraft.aero_tables is None or aircraft.aero_tables.lift is None:
        return float(aircraft.aero.cl_alpha_per_rad)
    return float(coefficient_slopes(trim.alpha_rad, trim.elevator_rad, aircraft).lift_per_rad)
