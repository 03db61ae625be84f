"""Back into the simulator: a model file with the coefficients identified from flight data.

:func:`updated_aircraft` takes an output-error fit of an aircraft
(:class:`~gffsim.identification.aircraft_model.AircraftIdentification`) and gives the aircraft
with the identified coefficients, every other value its model file's, and a ``[sources]``
entry for each identified coefficient that says how it was found: the method, the flight-data
file (by name and SHA-256), the time window, the outputs fitted, the estimate with its
colored-residual and Cramer-Rao standard errors, and the value it replaced.
:func:`write_updated_aircraft` writes it as a model file, atomically, never over an existing
file (:func:`gffsim.aircraft.files.write_aircraft`); every command then flies it
(``--aircraft gff14_flight.toml``).
"""

from __future__ import annotations

import hashlib
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from gffsim.errors import InputError, shown

if TYPE_CHECKING:
    from gffsim.aircraft.model import Aircraft
    from gffsim.identification.aircraft_model import AircraftIdentification

__all__ = ["data_file_label", "updated_aircraft", "write_updated_aircraft"]

METHOD = "flight test, output-error maximum likelihood (gffsim identify output-error)"

# theta name -> the model file's dotted field
_FIELDS = {
    "CD0": "aerodynamics.CD0",
    "oswald_efficiency": "aerodynamics.oswald_efficiency",
    "CL0": "aerodynamics.CL0",
    "CL_alpha_per_rad": "aerodynamics.CL_alpha_per_rad",
    "Cm0": "aerodynamics.Cm0",
    "Cm_alpha_per_rad": "aerodynamics.Cm_alpha_per_rad",
    "Cm_q_per_rad": "aerodynamics.Cm_q_per_rad",
    "Cm_delta_e_per_rad": "aerodynamics.Cm_delta_e_per_rad",
}


def data_file_label(path: str | os.PathLike[str]) -> str:
    """A flight-data file by name and SHA-256 (never an absolute path: the model file travels).

    Parameters
    ----------
    path
        The file read.

    Returns
    -------
    str
        ``"flight.bin, SHA-256 <hex>"``; the name alone when the file cannot be read.
    """
    target = Path(path)
    try:
        digest = hashlib.sha256(target.read_bytes()).hexdigest()
    except OSError:
        return shown(target.name)
    return f"{shown(target.name)}, SHA-256 {digest}"


def _window_text(fit: AircraftIdentification) -> str:
    parts = []
    for data in fit.model.data:
        parts.append(f"{float(data.time_s[0]):.3f} to {float(data.time_s[-1]):.3f} s")
    return "; ".join(parts)


def updated_aircraft(
    fit: AircraftIdentification,
    *,
    name: str,
    data_labels: Sequence[str] | None = None,
    base_label: str | None = None,
) -> tuple[Aircraft, str]:
    """The aircraft with the identified coefficients, and a header for its model file.

    Parameters
    ----------
    fit
        A converged fit (:func:`~gffsim.identification.aircraft_model.identify_aircraft`).
    name
        Name of the new aircraft (its ``[aircraft] name``).
    data_labels
        What the flight data was (for example :func:`data_file_label` of each file); default
        the data's own ``source``.
    base_label
        What the base aircraft was (``"built-in aircraft gff14"``); default its name.

    Returns
    -------
    tuple
        The new :class:`~gffsim.aircraft.Aircraft` (validated as a model file) and the header
        text for :func:`gffsim.aircraft.files.write_aircraft`.

    Raises
    ------
    InputError
        If the fit did not converge, an estimate is not finite, the name is the base
        aircraft's own, or the result does not validate as a model file (naming the field).
    """
    from gffsim.aircraft.files import aircraft_to_data, parse_aircraft

    result, base = fit.result, fit.model.aircraft
    if not result.converged:
        raise InputError(f"the fit did not converge ({result.reason}); no model file is written")
    if name == base.name:
        raise InputError(
            f"--name {shown(name)}: is the base aircraft's own name; give the identified model "
            "a name of its own"
        )
    estimates = result.parameters
    labels = list(data_labels) if data_labels is not None else [d.source for d in fit.model.data]
    data_text = "; ".join(shown(label) for label in labels)
    window = _window_text(fit)
    outputs = ", ".join(fit.model.output_names)
    fixed = [n for n in _FIELDS if n not in estimates]
    extras = [n for n in result.names if n not in _FIELDS]
    sources = dict(base.sources)
    for theta_name in fit.coefficients:
        e = estimates[theta_name]
        for what, number in (("value", e.value), ("standard error", e.std_error)):
            if not math.isfinite(number):
                raise InputError(
                    f"the {what} of {theta_name} is not finite; no model file is written"
                )
        prior = fit.prior[theta_name]
        sources[_FIELDS[theta_name]] = (
            f"{METHOD}: {theta_name} = {e.value:.6g} +- {e.std_error:.3g} (1 sigma, corrected "
            f"for colored residuals; Cramer-Rao {e.std_error_white:.3g}); data {data_text}, "
            f"window {window}; outputs {outputs}; held fixed: {', '.join(fixed) or 'none'}; "
            f"was {prior:.6g}"
        )
    updated = fit.aircraft.replace(
        name=name,
        description=f"{base.description} (coefficients identified from flight data)",
        sources=sources,
    )
    parse_aircraft(aircraft_to_data(updated), origin=f"the identified model '{shown(name)}'")
    lines = [
        f"{name}: {base.name} with coefficients identified from flight data "
        "(gffsim identify output-error).",
        f"Base aircraft: {base_label or base.name}. Data: {data_text}.",
        f"Window: {window}. Outputs fitted: {outputs}.",
        f"Estimated: {', '.join(fit.coefficients) or 'none'}"
        + (f" (with {', '.join(extras)})" if extras else "")
        + f"; held at the base aircraft's values: {', '.join(fixed) or 'none'}.",
        f"{result.iterations} iterations, {result.reason}.",
    ]
    lines += [
        f"{n} = {estimates[n].value:.6g} +- {estimates[n].std_error:.3g} (was {fit.prior[n]:.6g})"
        for n in fit.coefficients
    ]
    lines += [f"warning: {w}" for w in result.warnings]
    return updated, "\n".join(lines)


def write_updated_aircraft(
    fit: AircraftIdentification,
    path: str | os.PathLike[str],
    *,
    name: str | None = None,
    data_labels: Sequence[str] | None = None,
    base_label: str | None = None,
) -> Path:
    """Write the identified aircraft as a new model file, atomically; never over a file.

    Parameters
    ----------
    fit
        A converged fit.
    path
        The new ``.toml`` file; it must not exist, its folder must.
    name
        The new aircraft's name; default the file name without ``.toml``.
    data_labels
        What the flight data was (see :func:`updated_aircraft`).
    base_label
        What the base aircraft was.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    InputError
        As :func:`updated_aircraft`; and :class:`~gffsim.errors.ModelFileError` (an InputError)
        if the file exists or its folder does not.
    """
    from gffsim.aircraft.files import write_aircraft

    target = Path(path)
    aircraft, header = updated_aircraft(
        fit,
        name=name if name is not None else target.stem,
        data_labels=data_labels,
        base_label=base_label,
    )
    return write_aircraft(aircraft, target, header=header)
