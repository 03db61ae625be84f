"""Flight data: named channels in SI on one uniform time base, with where they came from.

:class:`FlightData` is what every reader returns (a simulate CSV, a CSV with a column map,
Parquet, an ArduPilot DataFlash log, a PX4 ULog) and what identification reads. Its channels
are named as simulate's CSV names them (``alpha_rad``, ``pitch_rate_radps``, ...), in SI and
radians. A sample inside a gap of the log (a channel silent for longer than the resampler
allows) is NaN and the gap is listed in :attr:`FlightData.gaps`: nothing is interpolated across
a gap silently, and writers leave those cells empty.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.errors import InputError, shown

__all__ = ["CHANNEL_UNITS", "FlightData", "Gap"]

# The channels gffsim knows, with their SI units. Readers may add others (a log's own fields),
# named with a unit suffix in the same style.
CHANNEL_UNITS: Mapping[str, str] = MappingProxyType(
    {
        "airspeed_mps": "m/s",  # true airspeed
        "alpha_rad": "rad",
        "theta_rad": "rad",
        "pitch_rate_radps": "rad/s",
        "altitude_m": "m",  # above sea level
        "distance_m": "m",
        "elevator_rad": "rad",  # positive trailing-edge down
        "thrust_N": "N",
        "throttle": "1",  # 0 idle to 1 full
        "nz_g": "g",  # load factor, positive up
        "a_x_mps2": "m/s^2",  # body-axis specific force, x forward
        "a_z_mps2": "m/s^2",  # body-axis specific force, z down (-g in level flight)
        "density_kgpm3": "kg/m^3",
        "pressure_Pa": "Pa",
        "temperature_K": "K",
        "qhat": "1",  # q c / (2 V)
        "pitch_acceleration_radps2": "rad/s^2",
        "CX": "1",
        "CZ": "1",
        "CL": "1",
        "CD": "1",
        "Cm": "1",
    }
)


@dataclass(frozen=True)
class Gap:
    """A stretch where a channel of the source had no sample for longer than allowed.

    Attributes
    ----------
    channel
        The channel's name (as in :attr:`FlightData.channels`).
    start_s, end_s
        The last sample before and the first sample after the gap [s], on the data's clock.
    """

    channel: str
    start_s: float
    end_s: float

    @property
    def length_s(self) -> float:
        """Length of the gap [s]."""
        return self.end_s - self.start_s


@dataclass(frozen=True)
class FlightData:
    """Named channels in SI sampled on one uniform time base.

    Attributes
    ----------
    time_s
        Sample times [s], shape ``(N,)``, strictly increasing with a uniform step. A log keeps
        its own clock (seconds since boot); a simulation starts at 0.
    channels
        Channel name -> values, each of shape ``(N,)`` [the units of :attr:`units`]. NaN only
        inside :attr:`gaps`.
    units
        Channel name -> unit text (``"rad"``, ``"m/s"``, ...), one per channel.
    source
        Where the data came from: a file path, or a short description.
    aircraft
        The aircraft flown (a built-in name, a model-file path), or None when unknown.
    gaps
        The gaps found while resampling.
    notes
        What an engineer should know when reading it (for example that a barometric altitude
        is relative to the ground at boot).
    origins
        Channel name -> what it was read from (``"ATT.Pitch"``, ``"alpha_meas_rad"``, ...).
    """

    time_s: NDArray[np.float64]
    channels: Mapping[str, NDArray[np.float64]]
    units: Mapping[str, str]
    source: str = "<data>"
    aircraft: str | None = None
    gaps: tuple[Gap, ...] = ()
    notes: tuple[str, ...] = ()
    origins: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        time_s = np.asarray(self.time_s, dtype=np.float64)
        if time_s.ndim != 1 or time_s.size < 2:
            raise InputError(f"{self.source}: flight data needs at least 2 samples")
        if not np.all(np.isfinite(time_s)) or np.any(np.diff(time_s) <= 0):
            raise InputError(f"{self.source}: time_s must be finite and strictly increasing")
        channels: dict[str, NDArray[np.float64]] = {}
        for name, values in self.channels.items():
            array = np.asarray(values, dtype=np.float64)
            if array.shape != time_s.shape:
                raise InputError(
                    f"{self.source}: channel '{shown(name)}' has {array.size} samples, "
                    f"time_s has {time_s.size}"
                )
            if np.any(np.isinf(array)):
                raise InputError(f"{self.source}: channel '{shown(name)}' has infinite values")
            array.setflags(write=False)
            channels[name] = array
        missing = sorted(set(channels) - set(self.units))
        if missing:
            raise InputError(f"{self.source}: channel '{shown(missing[0])}' has no unit")
        time_s.setflags(write=False)
        object.__setattr__(self, "time_s", time_s)
        object.__setattr__(self, "channels", MappingProxyType(channels))
        object.__setattr__(self, "units", MappingProxyType({n: self.units[n] for n in channels}))
        object.__setattr__(self, "origins", MappingProxyType(dict(self.origins)))

    # -- reading ------------------------------------------------------------------------------
    @property
    def n_samples(self) -> int:
        """Number of samples N."""
        return int(self.time_s.size)

    @property
    def dt_s(self) -> float:
        """Sample interval [s] (the mean step; the time base is uniform)."""
        return float((self.time_s[-1] - self.time_s[0]) / (self.time_s.size - 1))

    @property
    def names(self) -> tuple[str, ...]:
        """The channel names, in order."""
        return tuple(self.channels)

    def __contains__(self, name: object) -> bool:
        return name in self.channels

    def channel(self, name: str, *, carried_by: str | None = None) -> NDArray[np.float64]:
        """One channel's values.

        Parameters
        ----------
        name
            The channel's name, e.g. ``"alpha_rad"``.
        carried_by
            What would carry it (a log message such as ``"ARSP.Airspeed"``), for the error.

        Returns
        -------
        ndarray
            Shape ``(N,)``, read-only, in the channel's unit.

        Raises
        ------
        InputError
            If the data has no such channel; the message names it, and ``carried_by`` when
            given.
        """
        if name not in self.channels:
            where = f" (it comes from {carried_by})" if carried_by else ""
            have = ", ".join(self.channels) or "none"
            raise InputError(
                f"{self.source}: no channel '{shown(name)}'{where}; the data has: {have}"
            )
        return self.channels[name]

    def __getitem__(self, name: str) -> NDArray[np.float64]:
        return self.channel(name)

    def gaps_of(self, name: str) -> tuple[Gap, ...]:
        """The gaps of one channel."""
        return tuple(gap for gap in self.gaps if gap.channel == name)

    # -- new data from this one -----------------------------------------------------------------
    def window(self, start_s: float | None = None, end_s: float | None = None) -> FlightData:
        """The samples with ``start_s <= t <= end_s`` (either end open when None).

        Raises
        ------
        InputError
            If the window holds fewer than 2 samples; the message gives the data's time span.
        """
        start = -np.inf if start_s is None else float(start_s)
        end = np.inf if end_s is None else float(end_s)
        keep = (self.time_s >= start) & (self.time_s <= end)
        if np.count_nonzero(keep) < 2:
            raise InputError(
                f"{self.source}: the window {_span(start_s, end_s)} holds fewer than 2 samples; "
                f"the data runs from {self.time_s[0]:.6g} s to {self.time_s[-1]:.6g} s"
            )
        t0, t1 = float(self.time_s[keep][0]), float(self.time_s[keep][-1])
        gaps = tuple(g for g in self.gaps if g.end_s > t0 and g.start_s < t1)
        return FlightData(
            self.time_s[keep],
            {name: values[keep] for name, values in self.channels.items()},
            self.units,
            source=self.source,
            aircraft=self.aircraft,
            gaps=gaps,
            notes=self.notes,
            origins=self.origins,
        )

    def with_channels(
        self,
        channels: Mapping[str, ArrayLike],
        units: Mapping[str, str] | None = None,
        *,
        origins: Mapping[str, str] | None = None,
    ) -> FlightData:
        """This data with channels added or replaced.

        Parameters
        ----------
        channels
            Name -> values of shape ``(N,)``.
        units
            Name -> unit for each new channel; a name of :data:`CHANNEL_UNITS` may be left out.
        origins
            Name -> what each was computed or read from.
        """
        given = dict(units or {})
        new_units = dict(self.units)
        for name in channels:
            if name in given:
                new_units[name] = given[name]
            elif name in CHANNEL_UNITS:
                new_units[name] = CHANNEL_UNITS[name]
            elif name not in new_units:
                raise InputError(f"{self.source}: channel '{shown(name)}' needs a unit")
        merged = dict(self.channels)
        merged.update({name: np.asarray(v, dtype=np.float64) for name, v in channels.items()})
        return FlightData(
            self.time_s,
            merged,
            new_units,
            source=self.source,
            aircraft=self.aircraft,
            gaps=self.gaps,
            notes=self.notes,
            origins={**self.origins, **(origins or {})},
        )

    def complete(self, names: tuple[str, ...] | list[str]) -> NDArray[np.bool_]:
        """Which samples have every one of ``names`` (no NaN, i.e. outside every gap)."""
        good = np.ones(self.n_samples, dtype=bool)
        for name in names:
            good &= np.isfinite(self.channel(name))
        return good


def _span(start_s: float | None, end_s: float | None) -> str:
    start = "the start" if start_s is None else f"{start_s:.6g} s"
    end = "the end" if end_s is None else f"{end_s:.6g} s"
    return f"from {start} to {end}"
