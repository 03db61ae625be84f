"""Model parameters as a vector theta: named model-file fields, their units and plausible ranges.

A :class:`ParameterSet` maps chosen fields of an aircraft model file (``CD0``,
``aerodynamics.Cm_q_per_rad``, ``mass_kg`` ...) to a vector theta of shape ``(p,)`` and back
to an :class:`~gffsim.aircraft.Aircraft`; a matrix of shape ``(N, p)`` gives a batch of N
aircraft for the batched equations of motion (:func:`gffsim.aircraft.stack_aircraft`).

theta holds SI units and radians, like the aircraft: a field given in degrees in the model file
(``aerodynamics.alpha_max_deg``) is the radian entry ``alpha_max_rad`` of theta, and its bounds
are the file's range converted to radians. The bounds are the model file's plausible ranges
(the schema of :mod:`gffsim.aircraft.files`, listed in docs/model-file.md): there is one place
where they live. Reading them loads the model-file reader (pydantic) when the first parameter
set is made; importing this module does not.

Provenance stays with the aircraft: an aircraft made from theta keeps the base aircraft's name,
description, sources, engine, servo and sensors; none of them is part of theta. The thrust and
elevator limits are the aircraft's alone (the engine and servo read them from it), so a theta
holding ``thrust_max_N`` or ``elevator_max_rad`` changes what the engine and servo do.

Only the per-field ranges are checked. The model file's rules between fields (alpha_min below
alpha_max, idle thrust at most maximum thrust, the aspect ratio and radius of gyration, the
smallest elevator power) are not, so a theta can describe an aircraft that no model file would
load.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Sequence
from dataclasses import dataclass, fields
from functools import cache
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gffsim.aircraft.model import AeroDerivatives, Aircraft, stack_aircraft
from gffsim.errors import InputError, shown

if TYPE_CHECKING:  # annotation only: tomlfiles needs pydantic
    from gffsim.tomlfiles import Range

__all__ = ["MAX_BATCH", "PARAMETER_FIELDS", "Parameter", "ParameterSet", "acting"]

# model-file field -> the Aircraft field that holds it (an AeroDerivatives name for aero);
# the tables whose fields are the aircraft's own numbers (engine, servo and sensors are not)
_AIRCRAFT_FIELD: dict[str, str] = {
    "mass.mass_kg": "mass_kg",
    "mass.inertia_yy_kgm2": "inertia_yy_kgm2",
    "geometry.mean_chord_m": "mean_chord_m",
    "geometry.span_m": "span_m",
    "geometry.wing_area_m2": "wing_area_m2",
    "aerodynamics.CD0": "cd0",
    "aerodynamics.oswald_efficiency": "oswald_efficiency",
    "aerodynamics.CL0": "cl0",
    "aerodynamics.CL_alpha_per_rad": "cl_alpha_per_rad",
    "aerodynamics.Cm0": "cm0",
    "aerodynamics.Cm_alpha_per_rad": "cm_alpha_per_rad",
    "aerodynamics.Cm_q_per_rad": "cm_q_per_rad",
    "aerodynamics.Cm_delta_e_per_rad": "cm_delta_e_per_rad",
    "aerodynamics.alpha_min_deg": "alpha_min_rad",
    "aerodynamics.alpha_max_deg": "alpha_max_rad",
    "propulsion.thrust_max_N": "thrust_max_N",
    "propulsion.thrust_idle_N": "thrust_idle_N",
    "propulsion.thrust_offset_z_m": "thrust_offset_z_m",
    "controls.elevator_min_deg": "elevator_min_rad",
    "controls.elevator_max_deg": "elevator_max_rad",
}

PARAMETER_FIELDS: tuple[str, ...] = tuple(_AIRCRAFT_FIELD)
"""The model-file fields a parameter set may hold, dotted (``"aerodynamics.CD0"``)."""

# the tables of [aerodynamics.tables] and the linear terms each replaces (AeroTables fields)
_REPLACED_BY_TABLE: dict[str, tuple[str, tuple[str, ...]]] = {
    "lift": ("CL", ("cl0", "cl_alpha_per_rad")),
    "drag": ("CD", ("cd0", "oswald_efficiency")),
    "pitching_moment": ("Cm", ("cm0", "cm_alpha_per_rad")),
    "pitching_moment_elevator": (
        "Cm_elevator",
        ("cm0", "cm_alpha_per_rad", "cm_delta_e_per_rad"),
    ),
}

MAX_BATCH = 100_000
"""Most aircraft in one batch [-]: each row builds an aircraft object (about 60 us each here,
so 6 s for the most)."""

_AERO_FIELDS = frozenset(f.name for f in fields(AeroDerivatives))


def _number(value: float) -> str:
    return f"{value:.6g}"


@dataclass(frozen=True)
class Parameter:
    """One entry of theta: a model-file field, in SI units and radians.

    Attributes
    ----------
    name
        Name in theta, with its unit: the file's short name, ``_deg`` becoming ``_rad``
        (``"CD0"``, ``"Cm_q_per_rad"``, ``"alpha_max_rad"``).
    field
        Dotted model-file field (``"aerodynamics.alpha_max_deg"``).
    attribute
        The :class:`~gffsim.aircraft.Aircraft` field (or :class:`AeroDerivatives` field) that
        holds it (``"alpha_max_rad"``, ``"cd0"``).
    unit
        Unit of the value in theta (``"kg"``, ``"1/rad"``, ``"rad"``, ``""`` for none).
    lower, upper
        Plausible range in theta's unit: the model file's range, in radians for a ``_deg``
        field.
    file_range
        The model file's range itself (:class:`gffsim.tomlfiles.Range`, in the file's unit).
    """

    name: str
    field: str
    attribute: str
    unit: str
    lower: float
    upper: float
    file_range: Range

    @property
    def degrees_in_file(self) -> bool:
        """Whether the model file gives this value in degrees (theta holds radians)."""
        return self.field.endswith("_deg")

    def contains(self, value: float) -> bool:
        """Whether a value in theta's unit lies in the plausible range.

        Parameters
        ----------
        value
            The value [theta's unit: SI, rad].

        Returns
        -------
        bool
            True inside the range (open ends excluded, as in the model file).
        """
        r = self.file_range
        above = value > self.lower if r.low_open else value >= self.lower
        below = value < self.upper if r.high_open else value <= self.upper
        return bool(above and below)

    def range_text(self) -> str:
        """The plausible range in words, in theta's unit (and the file's, for degrees).

        Returns
        -------
        str
            E.g. ``0 to 1`` or ``-1.5708 to 1.5708 rad (-90 to 90 deg in the model file)``.
        """
        if not self.degrees_in_file:
            return self.file_range.text()
        return (
            f"{_number(self.lower)} to {_number(self.upper)} rad "
            f"({self.file_range.text()} in the model file)"
        )


@cache
def _parameters() -> dict[str, Parameter]:
    """Every possible parameter, keyed by dotted field, with its range from the schema."""
    from gffsim.aircraft.files import AircraftFile  # the schema (pydantic), on first use
    from gffsim.tomlfiles import schema_fields

    ranges = {f.name: f.range for f in schema_fields(AircraftFile)}
    table = {}
    for dotted, attribute in _AIRCRAFT_FIELD.items():
        file_range = ranges[dotted]
        if file_range is None:  # pragma: no cover - every numeric field has a range
            raise RuntimeError(f"{dotted} has no plausible range in the schema")
        short = dotted.rsplit(".", 1)[1]
        degrees = short.endswith("_deg")
        factor = math.pi / 180.0 if degrees else 1.0
        table[dotted] = Parameter(
            name=short.removesuffix("_deg") + "_rad" if degrees else short,
            field=dotted,
            attribute=attribute,
            unit="rad" if degrees else file_range.unit,
            lower=file_range.low * factor,
            upper=file_range.high * factor,
            file_range=file_range,
        )
    return table


def _lookup(name: str) -> Parameter:
    """The parameter a user's name means: dotted field, short file name or theta name."""
    table = _parameters()
    if name in table:
        return table[name]
    for parameter in table.values():
        if name in (parameter.name, parameter.field.rsplit(".", 1)[1]):
            return parameter
    known = [p.name for p in table.values()]
    close = difflib.get_close_matches(name, [*known, *table], n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    raise InputError(
        f"unknown parameter '{shown(name)}'{hint}; the parameters are {', '.join(known)}"
    )


def _aircraft_value(aircraft: Aircraft, attribute: str) -> Any:
    return getattr(aircraft.aero if attribute in _AERO_FIELDS else aircraft, attribute)


class ParameterSet:
    """An ordered set of model-file parameters, the entries of a vector theta.

    Parameters
    ----------
    names
        The parameters, in the order of theta. Each is a dotted model-file field
        (``"aerodynamics.Cm_q_per_rad"``), its short name (``"Cm_q_per_rad"``, ``"mass_kg"``,
        ``"alpha_max_deg"``) or its theta name (``"alpha_max_rad"``). Any of
        :data:`PARAMETER_FIELDS`; each at most once.

    Raises
    ------
    InputError
        For an empty list, an unknown name (naming it and the known ones) or a repeated one.

    Examples
    --------
    >>> import gffsim
    >>> from gffsim.parameters import ParameterSet
    >>> ps = ParameterSet(["CD0", "Cm_q_per_rad", "mass_kg"])
    >>> theta = ps.vector(gffsim.load_aircraft("gff14"))
    >>> heavier = ps.aircraft(gffsim.load_aircraft("gff14"), theta * [1.0, 1.0, 1.1])
    """

    def __init__(self, names: Sequence[str]) -> None:
        if isinstance(names, str):
            names = [names]
        if len(names) == 0:
            raise InputError("a parameter set needs at least one parameter")
        chosen: list[Parameter] = []
        for name in names:
            parameter = _lookup(str(name))
            if parameter in chosen:
                raise InputError(f"parameter {parameter.name} is named twice")
            chosen.append(parameter)
        self._parameters: tuple[Parameter, ...] = tuple(chosen)

    @property
    def parameters(self) -> tuple[Parameter, ...]:
        """The parameters, in theta's order."""
        return self._parameters

    @property
    def names(self) -> tuple[str, ...]:
        """Theta's names, with units (``"CD0"``, ``"Cm_q_per_rad"``, ``"alpha_max_rad"``)."""
        return tuple(p.name for p in self._parameters)

    @property
    def fields(self) -> tuple[str, ...]:
        """The dotted model-file fields, in theta's order."""
        return tuple(p.field for p in self._parameters)

    @property
    def units(self) -> tuple[str, ...]:
        """The unit of each entry of theta (SI, ``"rad"`` for angles, ``""`` for none)."""
        return tuple(p.unit for p in self._parameters)

    @property
    def lower(self) -> NDArray[np.float64]:
        """Lower plausible bounds, shape ``(p,)`` [theta's units]."""
        return np.array([p.lower for p in self._parameters])

    @property
    def upper(self) -> NDArray[np.float64]:
        """Upper plausible bounds, shape ``(p,)`` [theta's units]."""
        return np.array([p.upper for p in self._parameters])

    def __len__(self) -> int:
        return len(self._parameters)

    def __repr__(self) -> str:
        return f"ParameterSet({list(self.names)!r})"

    def index(self, name: str) -> int:
        """Position of a parameter in theta.

        Parameters
        ----------
        name
            Any name :class:`ParameterSet` accepts.

        Returns
        -------
        int
            Its index in theta.

        Raises
        ------
        InputError
            If the name is unknown or not in this set.
        """
        parameter = _lookup(name)
        if parameter not in self._parameters:
            raise InputError(f"parameter {parameter.name} is not in {self!r}")
        return self._parameters.index(parameter)

    def vector(self, aircraft: Aircraft) -> NDArray[np.float64]:
        """Theta of an aircraft, or of a batch of aircraft.

        Parameters
        ----------
        aircraft
            One aircraft, or a batch (:func:`~gffsim.aircraft.stack_aircraft`) of N.

        Returns
        -------
        numpy.ndarray
            Shape ``(p,)`` for one aircraft, ``(N, p)`` for a batch [SI, rad].

        Raises
        ------
        InputError
            For a parameter whose term the aircraft's tables replace (:meth:`check_tables`).
        """
        self.check_tables(aircraft)
        values = [
            np.asarray(_aircraft_value(aircraft, p.attribute), dtype=float)
            for p in self._parameters
        ]
        return np.stack(np.broadcast_arrays(*values), axis=-1)

    def check(self, theta: ArrayLike) -> NDArray[np.float64]:
        """Theta as a float array, after checking its shape, finiteness and ranges.

        Parameters
        ----------
        theta
            Shape ``(p,)`` or ``(N, p)`` [SI, rad].

        Returns
        -------
        numpy.ndarray
            A float copy of theta.

        Raises
        ------
        InputError
            One line naming the first bad entry (its row for a batch), its value and its
            plausible range; or the expected shape.
        """
        values = np.array(theta, dtype=float)  # a copy: the caller's array may change later
        if values.ndim not in (1, 2) or values.shape[-1] != len(self):
            raise InputError(
                f"theta has shape {values.shape}; {self!r} needs ({len(self)},) or (N, {len(self)})"
            )
        rows = values.reshape(-1, len(self))
        for k, parameter in enumerate(self._parameters):
            column = rows[:, k]
            r = parameter.file_range
            above = column > parameter.lower if r.low_open else column >= parameter.lower
            below = column < parameter.upper if r.high_open else column <= parameter.upper
            bad = np.flatnonzero(~(above & below))  # NaN fails both comparisons
            if bad.size:
                row = int(bad[0])
                where = f" in row {row}" if values.ndim == 2 else ""
                raise InputError(
                    f"parameter {parameter.name}{where} = {_number(column[row])} is outside the "
                    f"plausible range {parameter.range_text()}"
                )
        return values

    def aircraft(self, base: Aircraft, theta: ArrayLike) -> Aircraft:
        """The base aircraft with the values of theta.

        Parameters
        ----------
        base
            A single aircraft; every field not in the set is kept, including its name,
            description, sources, engine, servo and sensors.
        theta
            Shape ``(p,)`` [SI, rad], in the order of :attr:`names`.

        Returns
        -------
        Aircraft
            The changed copy (floats, not arrays); ``base`` is untouched.

        Raises
        ------
        InputError
            For a bad theta (see :meth:`check`), a batch as the base, or a parameter whose
            term the base's tables replace (:meth:`check_tables`).
        """
        values = self.check(theta)
        if values.ndim != 1:
            raise InputError(f"theta has shape {values.shape}; one aircraft needs ({len(self)},)")
        self._check_base(base)
        changes = {p.attribute: float(v) for p, v in zip(self._parameters, values, strict=True)}
        return base.replace(**changes)

    def batch(self, base: Aircraft, theta: ArrayLike) -> Aircraft:
        """N aircraft, one per row of theta, stacked for the batched equations of motion.

        Parameters
        ----------
        base
            A single aircraft, as for :meth:`aircraft`; its engine, servo and sensors are
            shared by every row.
        theta
            Shape ``(N, p)`` [SI, rad], N from 1 to :data:`MAX_BATCH`.

        Returns
        -------
        Aircraft
            A batch aircraft (:func:`~gffsim.aircraft.stack_aircraft`) whose numeric fields are
            arrays of shape ``(N,)``; row i equals ``self.aircraft(base, theta[i])``.

        Raises
        ------
        InputError
            As for :meth:`aircraft`, naming the row; or for a shape that is not ``(N, p)``.
        """
        shape = np.shape(theta)
        if len(shape) != 2 or not 1 <= shape[0] <= MAX_BATCH:
            raise InputError(
                f"theta has shape {shape}; a batch needs (N, {len(self)}) with N from 1 to "
                f"{MAX_BATCH:,}"
            )
        values = self.check(theta)
        self._check_base(base)
        aircraft = []
        for k, row in enumerate(values):
            try:
                aircraft.append(self.aircraft(base, row))
            except InputError as error:
                raise InputError(f"row {k} of theta: {error}") from None
        return stack_aircraft(aircraft)

    def check_tables(self, aircraft: Aircraft) -> None:
        """Refuse a parameter whose term the aircraft's tables replace.

        A tabulated coefficient is flown in place of its linear expression
        (:class:`gffsim.aircraft.AeroTables`): with a C_L table, C_L0 and C_L_alpha change
        nothing, so varying or identifying them would be meaningless. C_m_q always stays;
        C_m_delta_e stays with a C_m(alpha) table, C_D0 and e with no C_D table.

        Parameters
        ----------
        aircraft
            The aircraft (or batch) the parameters are read from or written to.

        Raises
        ------
        InputError
            One line naming the parameter and the table that replaces it.
        """
        tables = getattr(aircraft, "aero_tables", None)
        if tables is None:
            return
        for parameter in self._parameters:
            for axis in tables.axes:
                key, replaced = _REPLACED_BY_TABLE[axis]
                if parameter.attribute in replaced:
                    raise InputError(
                        f"parameter {parameter.name}: aircraft '{shown(aircraft.name)}' has the "
                        f"table [aerodynamics.tables] {key}, which replaces it; hold it fixed "
                        "(the table is what is flown)"
                    )

    def _check_base(self, base: Aircraft) -> None:
        if not isinstance(base, Aircraft):
            raise InputError(f"the base must be an Aircraft, not {type(base).__name__}")
        if np.ndim(base.mass_kg) != 0:
            raise InputError("the base must be a single aircraft, not a batch")
        self.check_tables(base)


def acting(names: Sequence[str], aircraft: Aircraft) -> tuple[str, ...]:
    """The parameters of ``names`` whose terms act on this aircraft: those no table replaces.

    Parameters
    ----------
    names
        Parameter names (model-file fields, as :class:`ParameterSet` takes).
    aircraft
        The aircraft; with no tables every name acts.

    Returns
    -------
    tuple of str
        ``names`` in order, without those :meth:`ParameterSet.check_tables` refuses.
    """
    tables = getattr(aircraft, "aero_tables", None)
    if tables is None:
        return tuple(names)
    replaced = {a for axis in tables.axes for a in _REPLACED_BY_TABLE[axis][1]}
    return tuple(n for n in names if _lookup(n).attribute not in replaced)
