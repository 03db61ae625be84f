"""Blockage corrections: solid blockage of wing and body, wake blockage, and what they do to q.

Pure and array-based. Sources:

- COB-2021-1010 §3 eqs 2-8 (the paper's solid-blockage numbers);
- Barlow, Rae & Pope, *Low-Speed Wind Tunnel Testing*, 3rd ed. 1999, §10.2 (solid blockage
  eps_sb = K tau1 V / C^1.5, wake blockage eps_wb = (S/4C) C_Du, and q = q_u (1 + 2 eps_t));
- Maskell, ARC R&M 3400, 1963 (separated-flow wake blockage, as Barlow §10.2 quotes it);
- Lamb, *Hydrodynamics*, 6th ed. 1932, §373 (added mass of a prolate spheroid), and the method
  of images (Glauert, ARC R&M 1566, 1933, §§3 and 16) for the computed chart factors.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.windtunnel.geometry import ChartFactors, TestModel, Tunnel

__all__ = [
    "MASKELL_BLOCKAGE_FACTOR",
    "SolidBlockage",
    "WakeBlockage",
    "WakeBlockageError",
    "computed_chart_factors",
    "doublet_tunnel_factor",
    "dynamic_pressure_factor",
    "solid_blockage",
    "solid_blockage_of",
    "spheroid_added_mass_coefficient",
    "wake_blockage_attached",
    "wake_blockage_maskell",
    "wake_induced_buoyancy",
]

# Maskell's blockage factor for a separated wake, theta ~ 5/2 for aspect ratios 1 to 10
# (Maskell R&M 3400 §2.7.3); eps_wb = (theta/2)(S/C) C_Ds = (5S/4C) C_Ds.
MASKELL_BLOCKAGE_FACTOR = 2.5


@dataclass(frozen=True)
class SolidBlockage:
    """Solid blockage of a wing-body model (COB-2021-1010 eqs 4, 6, 7, 8).

    Attributes
    ----------
    wing
        Wing solid blockage eps_sb,W [-] (eq 4).
    body
        Body solid blockage eps_sb,B [-] (eq 6).
    factors
        The K1, tau1 and K3 used.
    factors_computed
        True when the factors were computed rather than read from Barlow's charts.
    """

    wing: float
    body: float
    factors: ChartFactors
    factors_computed: bool = False

    @property
    def total(self) -> float:
        """Total solid blockage eps_sb = eps_sb,W + eps_sb,B [-] (eq 7)."""
        return self.wing + self.body

    @property
    def dynamic_pressure_factor(self) -> float:
        """q_c / q_u = 1 + 2 eps_sb [-] (eq 8, see :func:`dynamic_pressure_factor`)."""
        return float(dynamic_pressure_factor(self.total))


def dynamic_pressure_factor(total_blockage: ArrayLike) -> NDArray[np.float64]:
    """q_c / q_u for a total blockage eps_t, to first order: 1 + 2 eps_t.

    Blockage speeds the flow at the model up by eps_t, so q_c = q_u (1 + eps_t)^2, which
    Barlow, Rae & Pope 1999 (§10.2 and the summaries of chs 9-10) apply to first order,
    q = q_u (1 + 2 eps_t), consistent with their C = C_u (1 - 2 eps_t). The paper's eq 8 prints
    (1 + eps_t)^2 = 1.001652 for eps_t = 8.26e-4: that is 1 + 2 eps_t (the square is
    1.0016527). The neglected eps_t^2 (7e-7 here) is far below balance accuracy.

    Parameters
    ----------
    total_blockage
        eps_t = eps_sb + eps_wb [-].

    Returns
    -------
    numpy.ndarray
        q_c / q_u [-].
    """
    return 1.0 + 2.0 * np.asarray(total_blockage, dtype=float)  # Barlow, Rae & Pope 1999 §10.2


def solid_blockage(
    wing_volume_m3: float,
    body_volume_m3: float,
    tunnel_area_m2: float,
    factors: ChartFactors,
    *,
    factors_computed: bool = False,
) -> SolidBlockage:
    """Solid blockage of the wing and the body.

    eps_sb,W = K1 tau1 V_wing / C^1.5 and eps_sb,B = K3 tau1 V_body / C^1.5 (Barlow, Rae & Pope
    1999 §10.2; COB-2021-1010 eqs 4 and 6).

    Parameters
    ----------
    wing_volume_m3
        Volume of both wings [m^3].
    body_volume_m3
        Body volume [m^3].
    tunnel_area_m2
        Test-section area C [m^2].
    factors
        K1, tau1, K3 [-].
    factors_computed
        Recorded in the result: whether the factors were computed rather than read off charts.

    Returns
    -------
    SolidBlockage
        The wing and body blockage and their total.
    """
    scale = tunnel_area_m2**1.5
    wing = factors.k1 * factors.tau1 * wing_volume_m3 / scale  # COB-2021-1010 eq 4
    body = factors.k3 * factors.tau1 * body_volume_m3 / scale  # COB-2021-1010 eq 6
    return SolidBlockage(float(wing), float(body), factors, factors_computed)


def solid_blockage_of(model: TestModel, tunnel: Tunnel) -> SolidBlockage:
    """Solid blockage of a model in a tunnel, with its chart factors or computed ones.

    Parameters
    ----------
    model
        The test model; its ``chart_factors`` are used when given.
    tunnel
        The tunnel.

    Returns
    -------
    SolidBlockage
        As :func:`solid_blockage`.
    """
    computed = model.chart_factors is None
    factors = computed_chart_factors(model, tunnel) if computed else model.chart_factors
    assert factors is not None
    return solid_blockage(
        model.wing_volume_m3,
        model.body_volume_m3,
        tunnel.area_m2,
        factors,
        factors_computed=computed,
    )


def spheroid_added_mass_coefficient(diameter_over_length: float) -> float:
    """Axial added-mass coefficient k of a prolate spheroid (Lamb 1932 §373).

    k = alpha0 / (2 - alpha0), alpha0 = (2 (1 - e^2) / e^3) (artanh(e) - e), with eccentricity
    e = sqrt(1 - (d/l)^2). A sphere gives 1/2; a slender body tends to 0.

    Parameters
    ----------
    diameter_over_length
        d/l of the spheroid, in (0, 1] [-].

    Returns
    -------
    float
        k [-].
    """
    ratio = float(diameter_over_length)
    if not 0.0 < ratio <= 1.0:
        raise ValueError(f"diameter_over_length must be in (0, 1], got {ratio:g}")
    if ratio == 1.0:
        return 0.5
    e = np.sqrt(1.0 - ratio**2)
    alpha0 = 2.0 * (1.0 - e**2) / e**3 * (np.arctanh(e) - e)  # Lamb 1932 §373
    return float(alpha0 / (2.0 - alpha0))


def doublet_tunnel_factor(width_over_height: float) -> float:
    """Tunnel factor tau of a small body on the axis of a closed rectangular section.

    A body is an axial doublet of strength (1 + k) V U; its images in the four walls are like
    doublets at (m B, n H), so the blockage at the body is
    eps = (1 + k) V / (4 pi) * sum' 1 / ((m B)^2 + (n H)^2)^1.5 = (1 + k) tau V / C^1.5
    (method of images, Glauert R&M 1566 §16). The lattice sum is done exactly: over n by Poisson
    summation (a Bessel-K1 series), over m in closed form (zeta(2)).

    Parameters
    ----------
    width_over_height
        B/H [-].

    Returns
    -------
    float
        tau = C^1.5 / (4 pi) * sum' [-]; 0.7188 for a square section.
    """
    from scipy.special import k1 as bessel_k1  # here, not at the top: `gffsim tunnel --help`
    from scipy.special import zeta  # needs no scipy

    ratio = float(width_over_height)
    breadth, height = ratio, 1.0  # only the shape matters
    # column m = 0 (images straight above and below): sum_{n != 0} 1/|n H|^3 = 2 zeta(3) / H^3
    total = 2.0 * float(zeta(3.0)) / height**3
    # columns m != 0, a = |m| B, by Poisson summation over n (k and -k):
    # sum_n (a^2 + (nH)^2)^-1.5 = (2/(H a^2)) [1 + sum_{k>=1} 4 pi k (a/H) K1(2 pi k a/H)];
    # the leading terms sum over m to (2/(H B^2)) 2 zeta(2)
    total += 2.0 / (height * breadth**2) * 2.0 * float(zeta(2.0))
    m = np.arange(1, 400)[:, None]
    k = np.arange(1, 400)[None, :]
    argument = 2.0 * np.pi * k * m * breadth / height
    keep = argument < 700.0
    a = m * breadth
    terms = np.where(
        keep, 8.0 * np.pi * k / (height**2 * a) * bessel_k1(np.where(keep, argument, 1.0)), 0.0
    )
    total += 2.0 * float(np.sum(terms))  # m and -m
    return float((breadth * height) ** 1.5 / (4.0 * np.pi) * total)


def computed_chart_factors(model: TestModel, tunnel: Tunnel) -> ChartFactors:
    """K1, tau1 and K3 from formulas, where Barlow's charts are not read.

    - K1 = 1 + t/c: the doublet strength of an elliptic section per unit volume (potential
      flow, Glauert R&M 1566 §§16-17), with the mean thickness ratio of eq 2;
    - K3 = 1 + k(d/l): the same for a body, with the axial added mass k of the spheroid of the
      same fineness ratio (Lamb 1932 §373);
    - tau1 = :func:`doublet_tunnel_factor` of B/H (the small-model limit; the span effect on
      tau1 is neglected).

    These factors are normalised so that eps_sb = K tau1 V / C^1.5 with a unit doublet image
    sum; only the products K1 tau1 and K3 tau1 compare with Barlow's charts (for the paper's GFF
    in ITA's tunnel K3 tau1 = 0.778 against 0.94 x 0.84 = 0.790 from the charts).

    Parameters
    ----------
    model
        The test model.
    tunnel
        The tunnel.

    Returns
    -------
    ChartFactors
        Computed K1, tau1, K3 [-].
    """
    tau1 = doublet_tunnel_factor(tunnel.width_over_height)
    k1 = 1.0 + model.mean_thickness_ratio
    k3 = 1.0 + spheroid_added_mass_coefficient(model.fineness_ratio)
    return ChartFactors(k1=k1, tau1=tau1, k3=k3)


def wake_blockage_attached(cd_uncorrected: ArrayLike, area_ratio: float) -> NDArray[np.float64]:
    """Wake blockage in attached flow, eps_wb = (S / 4C) C_Du (Barlow, Rae & Pope 1999 §10.2).

    Parameters
    ----------
    cd_uncorrected
        Uncorrected drag coefficient C_Du [-].
    area_ratio
        Model reference area over tunnel area, S/C [-].

    Returns
    -------
    numpy.ndarray
        eps_wb [-], shaped like ``cd_uncorrected``.
    """
    return 0.25 * area_ratio * np.asarray(cd_uncorrected, dtype=float)


def wake_induced_buoyancy(
    cd_uncorrected: ArrayLike, solid_blockage_total: float
) -> NDArray[np.float64]:
    """Drag increment of the wake-induced pressure gradient on the model, -eps_sb C_Du.

    The wake's images speed the flow up along the test section; the pressure gradient that
    goes with it pushes the model's volume downstream, a buoyancy drag in proportion to both
    the solid blockage and the drag. Barlow, Rae & Pope 1999 §9 give the corrected drag of an
    aerofoil as C_d = C_du (1 - 3 eps_sb - 2 eps_wb): 2 (eps_sb + eps_wb) is the dynamic
    pressure, the third eps_sb is this term. The same holds in three dimensions: the wake is a
    source of strength V S C_Du / 2, the axial velocity gradient of its wall images at the
    model is (V S C_Du / 2) sum'(1/rho^3) / (4 pi), and that lattice sum is the one that sets
    the solid blockage eps_sb = (1 + k) V_b sum'(1/rho^3) / (4 pi) of the model's doublet, so
    the buoyancy drag (1 + k) V_b rho V du/dx is eps_sb q S C_Du (about -0.5e-4 in C_D for the
    GFF at 10 deg).

    Parameters
    ----------
    cd_uncorrected
        Uncorrected drag coefficient C_Du [-].
    solid_blockage_total
        eps_sb [-].

    Returns
    -------
    numpy.ndarray
        Delta C_D [-], to add to the drag coefficient.
    """
    return -float(solid_blockage_total) * np.asarray(cd_uncorrected, dtype=float)


class WakeBlockageError(ValueError):
    """Maskell's wake blockage has no finite solution; ``index`` is the first bad point.

    Parameters
    ----------
    message
        What failed.
    index
        Index of the first point without a finite, positive solution.
    """

    def __init__(self, message: str, index: int) -> None:
        super().__init__(message)
        self.index = index


@dataclass(frozen=True)
class WakeBlockage:
    """Wake blockage of Maskell's separated-flow form, per point.

    Attributes
    ----------
    epsilon
        eps_wb [-].
    separated_drag
        The separated part C_Du - C_Di - C_D0, clamped at zero, uncorrected [-].
    iterations
        0: the fixed point is solved in closed form.
    """

    epsilon: NDArray[np.float64]
    separated_drag: NDArray[np.float64]
    iterations: int


def wake_blockage_maskell(
    cd_uncorrected: ArrayLike,
    cl_uncorrected: ArrayLike,
    cd0_uncorrected: ArrayLike,
    induced_drag_factor_uncorrected: ArrayLike,
    area_ratio: float,
    solid_blockage_total: float,
) -> WakeBlockage:
    """Maskell's wake blockage for attached plus separated flow, solved exactly.

    eps_wb = (S/4C) C_D0 + (5S/4C) (C_D - C_Di - C_D0), C_Di = k C_L^2, the separated part
    clamped at zero (Maskell R&M 3400; Barlow, Rae & Pope 1999 §10.2). The coefficients are the
    corrected ones, which depend on eps_t = eps_sb + eps_wb: every term scales as
    1/(1 + 2 eps_t) (:func:`dynamic_pressure_factor`), so
    eps_wb = (S/4C) (C_D0u + 5 C_Dsu) / (1 + 2 (eps_sb + eps_wb)), a quadratic in eps_wb,
    is solved in closed form (a fixed-point iteration crawls, or swings, for a large drag).

    Parameters
    ----------
    cd_uncorrected
        C_Du per point [-].
    cl_uncorrected
        C_Lu per point [-].
    cd0_uncorrected
        C_D0 of the uncorrected polar C_Du = C_D0 + k C_Lu^2, per point or one value [-].
    induced_drag_factor_uncorrected
        k of that polar, per point or one value [-].
    area_ratio
        S/C [-].
    solid_blockage_total
        eps_sb [-].

    Returns
    -------
    WakeBlockage
        eps_wb and the separated drag per point.
    """
    cd = np.asarray(cd_uncorrected, dtype=float)
    cl = np.asarray(cl_uncorrected, dtype=float)
    cd0 = np.broadcast_to(np.asarray(cd0_uncorrected, dtype=float), cd.shape)
    k = np.broadcast_to(np.asarray(induced_drag_factor_uncorrected, dtype=float), cd.shape)
    separated = np.maximum(cd - k * cl**2 - cd0, 0.0)  # clamped at zero
    # Maskell: eps_wb = (S/4C) C_D0 + (theta/2)(S/C) C_Ds, theta = 5/2
    numerator = area_ratio * (0.25 * cd0 + 0.5 * MASKELL_BLOCKAGE_FACTOR * separated)
    # eps = N / (b + 2 eps), b = 1 + 2 eps_sb: the positive root of 2 eps^2 + b eps - N = 0
    b = 1.0 + 2.0 * solid_blockage_total
    with np.errstate(all="ignore"):
        epsilon = 2.0 * numerator / (b + np.sqrt(b * b + 8.0 * numerator))  # no cancellation
    if not np.all(np.isfinite(epsilon) & (epsilon >= 0.0)):
        worst = int(np.flatnonzero(~(np.isfinite(epsilon) & (epsilon >= 0.0)))[0])
        raise WakeBlockageError("eps_wb is not a finite positive number", worst)
    return WakeBlockage(epsilon, separated, 0)
