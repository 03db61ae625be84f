"""The pydantic schemas of the tunnel and test-model files (read by :mod:`gffsim.windtunnel.files`).

Built on first use: :mod:`gffsim.windtunnel.files` imports this module when a file is parsed or
its table documented, so ``gffsim tunnel --help`` does not build the schemas (about 80 ms).
Every numeric field has a plausible range (:class:`gffsim.tomlfiles.Range`).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Self, get_args

from pydantic import AfterValidator, BaseModel, Field, model_validator

from gffsim.tomlfiles import Range, StrictSection, one_line, schema_fields
from gffsim.windtunnel.geometry import ChartFactors, TestModel, Tunnel

__all__ = ["ModelFile", "TunnelFile", "fields_markdown"]


_Section = StrictSection


_Name = Annotated[str, Field(min_length=1, max_length=80), AfterValidator(one_line)]
_Text = Annotated[str, Field(max_length=2000)]

# Plausible ranges: from a desk-top tunnel to the largest (NFAC, 24 m x 37 m), low speed (the
# corrections are incompressible ones), and tight enough that nothing can overflow.
_Length = Annotated[float, Range(0.05, 50.0, "m")]


class _TunnelSection(_Section):
    name: _Name = Field(description="short identifier")
    description: _Text = Field(default="", description="free text")
    width_m: _Length = Field(description="test-section breadth B")
    height_m: _Length = Field(description="test-section height H")
    length_m: Annotated[float, Range(0.1, 200.0, "m")] = Field(description="test-section length")
    max_airspeed_mps: Annotated[float, Range(1.0, 170.0, "m/s")] = Field(
        description="highest airspeed (Mach 0.5 at most: the corrections are incompressible)"
    )
    static_pressure_gradient_Pa_per_m: Annotated[float, Range(-1000.0, 1000.0, "Pa/m")] = Field(
        default=0.0, description="empty-tunnel dp/dx for horizontal buoyancy"
    )
    circuit: Literal["open", "closed"] = Field(
        default="closed",
        description="open: the air comes from the room at rest, so the test-section static "
        "pressure is the barometric one less q; closed: no such relation",
    )
    run_to_run_std_CL: Annotated[float, Range(0.0, 0.1)] | None = Field(
        default=None,
        description="the facility's run-to-run standard deviation of C_L (optional; when "
        "absent it is estimated from the runs of each test)",
    )


def _known_fields(schema: type[BaseModel]) -> set[str]:
    known = set()
    for section, info in schema.model_fields.items():
        # an optional table is annotated `Section | None`: look inside the union
        for kind in (info.annotation, *get_args(info.annotation)):
            known |= {f"{section}.{name}" for name in getattr(kind, "model_fields", {})}
    return known


class TunnelFile(_Section):
    """Schema of a tunnel file: a ``[tunnel]`` table and ``[sources]``."""

    tunnel: _TunnelSection
    sources: dict[str, str] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _check_sources(self) -> Self:
        unknown = sorted(set(self.sources) - _known_fields(type(self)))
        if unknown:
            raise ValueError(f"sources names unknown field {unknown[0]!r}")
        return self

    def to_tunnel(self) -> Tunnel:
        """The validated file as a :class:`Tunnel`."""
        t = self.tunnel
        return Tunnel(
            name=t.name,
            description=t.description,
            width_m=t.width_m,
            height_m=t.height_m,
            length_m=t.length_m,
            max_airspeed_mps=t.max_airspeed_mps,
            static_pressure_gradient_Pa_per_m=t.static_pressure_gradient_Pa_per_m,
            circuit=t.circuit,
            run_to_run_std_CL=t.run_to_run_std_CL,
            sources=dict(self.sources),
        )


class _ModelSection(_Section):
    name: _Name = Field(description="short identifier")
    description: _Text = Field(default="", description="free text")


_ModelLength = Annotated[float, Range(0.01, 40.0, "m")]
_Volume = Annotated[float, Range(0.0, 1000.0, "m^3")]
_Thickness = Annotated[float, Range(0.0, 0.5, low_open=True)]
_Factor = Annotated[float, Range(0.5, 2.0)]


class _ModelGeometrySection(_Section):
    span_m: _ModelLength = Field(description="wing span b")
    mean_chord_m: _ModelLength = Field(description="mean aerodynamic chord")
    wing_area_m2: Annotated[float, Range(1e-4, 1000.0, "m^2")] = Field(
        description="reference area S"
    )
    thickness_ratio_root: _Thickness = Field(description="root t/c")
    thickness_ratio_tip: _Thickness = Field(description="tip t/c")
    wing_volume_m3: _Volume = Field(description="volume of both wings")
    body_volume_m3: _Volume = Field(description="body volume")
    body_diameter_m: _ModelLength = Field(description="effective body diameter")
    body_length_m: _ModelLength = Field(description="body length")
    trailing_vortex_span_ratio: Annotated[float, Range(0.5, 1.0)] = Field(
        default=0.8, description="span of the trailing vortices over the span, b_v/b"
    )

    @model_validator(mode="before")
    @classmethod
    def _renamed(cls, data: Any) -> Any:
        if isinstance(data, dict) and "vortex_span_ratio" in data:
            raise ValueError(
                "vortex_span_ratio (b_e/b) is replaced by trailing_vortex_span_ratio = b_v/b "
                "(about 0.8); gffsim computes b_e = (b + b_v)/2"
            )
        return data

    @model_validator(mode="after")
    def _check(self) -> Self:
        if self.body_diameter_m > self.body_length_m:
            raise ValueError("body_diameter_m must not exceed body_length_m")
        return self


class _BalanceSection(_Section):
    reference_from_balance_m: list[Annotated[float, Range(-20.0, 20.0, "m")]] = Field(
        default=[0.0, 0.0, 0.0],
        min_length=3,
        max_length=3,
        description="r_ref - r_bal, body axes x fwd, y right, z down",
    )
    reference_x_over_chord: Annotated[float, Range(-2.0, 3.0)] | None = Field(
        default=None, description="moment reference aft of the mean-chord leading edge, x/c"
    )


class _ChartFactorsSection(_Section):
    k1: _Factor = Field(description="wing body-shape factor K1")
    tau1: _Factor = Field(description="tunnel/span factor tau1")
    k3: _Factor = Field(description="body-shape factor K3")


class ModelFile(_Section):
    """Schema of a test-model file: ``[model]``, ``[geometry]``, ``[balance]``,
    ``[chart_factors]`` (optional: computed when absent) and ``[sources]``."""

    model: _ModelSection
    geometry: _ModelGeometrySection
    balance: _BalanceSection = Field(default_factory=_BalanceSection)
    chart_factors: _ChartFactorsSection | None = None
    sources: dict[str, str] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _check_sources(self) -> Self:
        unknown = sorted(set(self.sources) - _known_fields(type(self)))
        if unknown:
            raise ValueError(f"sources names unknown field {unknown[0]!r}")
        return self

    def to_model(self) -> TestModel:
        """The validated file as a :class:`TestModel`."""
        g, b, c = self.geometry, self.balance, self.chart_factors
        return TestModel(
            name=self.model.name,
            description=self.model.description,
            span_m=g.span_m,
            mean_chord_m=g.mean_chord_m,
            wing_area_m2=g.wing_area_m2,
            thickness_ratio_root=g.thickness_ratio_root,
            thickness_ratio_tip=g.thickness_ratio_tip,
            wing_volume_m3=g.wing_volume_m3,
            body_volume_m3=g.body_volume_m3,
            body_diameter_m=g.body_diameter_m,
            body_length_m=g.body_length_m,
            trailing_vortex_span_ratio=g.trailing_vortex_span_ratio,
            reference_from_balance_m=(
                b.reference_from_balance_m[0],
                b.reference_from_balance_m[1],
                b.reference_from_balance_m[2],
            ),
            reference_x_over_chord=b.reference_x_over_chord,
            chart_factors=None if c is None else ChartFactors(c.k1, c.tau1, c.k3),
            sources=dict(self.sources),
        )


def fields_markdown(schema: type[BaseModel]) -> str:
    """The table of every field of a tunnel or model file, with unit, meaning and range.

    the gffsim documentation (docs/windtunnel.md in the source repository) carries these
    tables, kept up to date by the test suite, so the documented ranges are the ones checked
    on load.

    Parameters
    ----------
    schema
        :class:`TunnelFile` or :class:`ModelFile`.

    Returns
    -------
    str
        A Markdown table, one row per field, in file order.
    """
    lines = ["| field | unit | meaning | plausible range |", "|---|---|---|---|"]
    for item in schema_fields(schema):
        if item.name == "sources":
            continue
        unit = item.range.unit.replace("^2", "²").replace("^3", "³") if item.range else ""
        if item.range is not None:
            bounds = item.range.text(unit=False)
        elif item.name.endswith(".circuit"):
            bounds = '"open" or "closed"'
        else:
            bounds = "text, one line" if item.name.endswith(".name") else "text"
        meaning = item.description.replace("|", "\\|")
        lines.append(f"| `{item.name}` | {unit} | {meaning} | {bounds} |")
    lines.append('| `sources` | | `"table.field" = "text"`: where each value comes from | |')
    return "\n".join(lines) + "\n"
