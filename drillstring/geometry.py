"""The one pipe geometry: pipe body, tool joint, unit length and mass, and the wellbore.

Every stage that needs a drill pipe's dimensions reads them here: the simulator config
(:class:`drillstring.config.Geometry` holds a :class:`PipeUnit` and a :class:`Wellbore`),
the virtual FSI lab (:mod:`drillstring.beam`, the clamped–clamped unit) and the CFD
section (:func:`drillstring.cfd.section.paper_pipe_unit`). Values are SI and every field
names its unit (``_m``, ``_kg``, ``_pa``).

The paper's unit (Galagedarage Don & Rideout 2022, §2.1.2 and §4: "an API 5D drill pipe
connection beneath two half pipe segments", 10 m class, E = 200 GPa) is the reference
20-sim model's element: 3½ in 13.30 lb/ft EU drill pipe (OD 3.5 in, r_o = 44.45 mm;
ID 2.764 in, r_i = 35.1 mm), 196.8 kg over 9.32 m including its tool joint, with an
NC38 tool joint of 5 in OD (r = 63.5 mm).

Tool-joint data, API Spec 5DP / ISO 11961 (adopted unchanged as GOST 32696-2014; the
values below are that standard's drill-pipe table as tabulated in the public catalogue
``yakut89sersh/pipe-catalog``, ``drill_pipes_data.json``), for 88.9 × 9.35 mm
(3½ in 13.30 lb/ft) EU pipe with an NC38 connection:

========  ==============  ==============  =================  =================
grade     joint OD        joint ID        pin tong length    box tong length
========  ==============  ==============  =================  =================
E-75      4¾ in, 120.7 mm 2 11/16 in, 68.3  8 in, 203.2 mm   10½ in, 266.7 mm
X-95      5 in, 127.0 mm  2 9/16 in, 65.1   8 in, 203.2 mm   10½ in, 266.7 mm
G-105     5 in, 127.0 mm  2 7/16 in, 61.9   8 in, 203.2 mm   10½ in, 266.7 mm
S-135     5 in, 127.0 mm  2⅛ in, 54.0       8 in, 203.2 mm   10½ in, 266.7 mm
========  ==============  ==============  =================  =================

The paper names no grade; a 5 in joint is that of grades X-95 and up, and the unit here
takes the X-95 joint's bore (2 9/16 in). The made-up joint's length outside the pipe
body is the pin tong length plus the box tong length, 18½ in = 0.4699 m.

Two presets of the same unit, because the two sources round the joint radius apart:

* :data:`PAPER_UNIT` — the API joint, r = 2.5 in = 63.5 mm, so the concentric gap to
  the r_w = 0.1 m wellbore is 36.5 mm, the top of the case study's d_min box. The CFD
  stage's section and the shipped OpenFOAM campaign use it.
* :data:`REFERENCE_2022_UNIT` — the joint as the reference 20-sim file writes it,
  r = 0.06354 m (the file's rounding; reference model §Parameters). Preset
  ``reference-2022`` keeps it so the simulator reproduces the file exactly.

Both keep the file's bore radius 35.1 mm (2.764 in / 2 = 35.103 mm).

The catalogue (:data:`CATALOGUE`, :data:`HOLES`) holds one drill pipe per API size from
2⅞ to 6⅝ in, one heavy-weight pipe, three drill collars and the bit sizes 6 to 12¼ in;
a string of several sizes is a tuple of :class:`StringSection` (drill pipe over
heavy-weight pipe over collars) whose :func:`element_units` gives each element its own
unit. Every catalogue unit is 9.32 m long, the paper's unit (a Range 2 joint, API Spec
5DP: 27–30 ft), so that two sizes differ in their cross-section only — what the
modifying factor of the paper's further work compares. Masses are steel at
:data:`STEEL_DENSITY_KG_M3` over body and joint (API Spec 5DP's plain-end weight
w = 10.69 (D − t) t lb/ft, D and t in inches, is that density: 10.69/(12π) lb/in³);
the paper's unit keeps the reference file's 196.8 kg.

Drill pipe rows (API Spec 5DP / ISO 11961 = GOST 32696-2014 via the same
``drill_pipes_data.json``; grade X-95 joints, the grade of the paper's 5 in NC38 joint;
pin + box tong length is the joint's length):

=======================  ======  =====  ===========  ========  ========  ============
unit                     OD in   ID in  joint        joint OD  joint ID  tong lengths
=======================  ======  =====  ===========  ========  ========  ============
2⅞ in 10.40 lb/ft EU     2.875   2.151  NC31         4⅛ in     2 in      7 + 9 in
3½ in 13.30 lb/ft EU     3.500   2.764  NC38         5 in      2 9/16    8 + 10½ in
4 in 14.00 lb/ft IU      4.000   3.340  NC40         5¼ in     2 11/16   7 + 10 in
4½ in 16.60 lb/ft IEU    4.500   3.826  NC46         6¼ in     3 in      7 + 10 in
5 in 19.50 lb/ft IEU     5.000   4.276  NC50         6⅝ in     3½ in     7 + 10 in
5½ in 21.90 lb/ft IEU    5.500   4.778  5½ FH        7 in      3¾ in     8 + 10 in
6⅝ in 25.20 lb/ft IEU    6.625   5.965  6⅝ FH        8 in      5 in      8 + 11 in
=======================  ======  =====  ===========  ========  ========  ============

(6⅝ in: the table's X-95 joint for the 0.330 in wall is 8 in × 5 in.)

Drill collars (API Spec 7-1 drill-collar table as published by manufacturers, e.g.
victor-industrial.com "Drill Collar", drill collar number = connection and OD in tenths
of an inch): NC35-47 4¾ × 2 in, NC46-65 6½ × 2¼ in, NC56-80 8 × 2 13/16 in. A collar has
no tool joint (``tool_joint=None``): its connection OD is its body's.

Heavy-weight drill pipe: the conventional 5 in design (tube 5 in OD × 3 in ID, NC50 joint
6⅝ in × 3 1/16 in, 49.3 lb/ft class). No public table of heavy-weight dimensions was found
with the project's search tool, so this row is the usual design from memory, not a cited
table: its joint length here is the 5 in drill pipe's 17 in, its centre wear pad is left
out. Use it as an indicative section.

Examples
--------
>>> u = PAPER_UNIT
>>> round(u.body.outer_radius_m * 1e3, 2), round(u.tool_joint.outer_radius_m * 1e3, 2)
(44.45, 63.5)
>>> round(u.mass_per_length_kg_m, 4), round(PAPER_WELLBORE.gap_m(u) * 1e3, 2)
(21.1159, 36.5)
>>> REFERENCE_2022_UNIT.tool_joint.outer_radius_m
0.06354
>>> [x.name for x in element_units((StringSection(PAPER_UNIT, 2),))]
['3.5in-13.30-NC38', '3.5in-13.30-NC38']
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

from drillstring.checks import check_field
from drillstring.errors import SimulationError
from rsm.units import to_si

#: One inch in metres, from the unit registry.
INCH_M = to_si("in")[1]


def _check_radii(section: str, obj: Tube | ToolJoint) -> None:
    check_field(section, obj, "outer_radius_m", "m", positive=True)
    check_field(section, obj, "inner_radius_m", "m", 0.0, obj.outer_radius_m,
                why="the bore is inside the wall: 0 <= inner_radius_m < outer_radius_m")
    if obj.inner_radius_m == obj.outer_radius_m:
        raise SimulationError(f"{section}.inner_radius_m = {obj.inner_radius_m} m equals "
                              "outer_radius_m: no wall is left")


@dataclass(frozen=True)
class Tube:
    """A hollow steel cylinder (pipe body or tool joint): outer and inner radius, m."""

    outer_radius_m: float
    inner_radius_m: float

    def __post_init__(self) -> None:
        _check_radii("tube", self)

    @classmethod
    def from_inches(cls, od_in: float, id_in: float) -> Tube:
        """A tube from a table's outside and inside diameters in inches.

        >>> round(Tube.from_inches(3.5, 2.764).inner_radius_m * 1e3, 4)
        35.1028
        """
        return cls(od_in * INCH_M / 2, id_in * INCH_M / 2)

    @property
    def polar_moment_m4(self) -> float:
        """Polar second moment of area J = π/2·(r_o⁴ − r_i⁴), m⁴."""
        return math.pi / 2.0 * (self.outer_radius_m ** 4 - self.inner_radius_m ** 4)

    @property
    def bore_area_m2(self) -> float:
        """Area of the bore π·r_i², m² (its fluid moves with the pipe)."""
        return math.pi * self.inner_radius_m ** 2


@dataclass(frozen=True)
class ToolJoint:
    """The threaded connection: its tube and its length outside the pipe body.

    ``length_m`` is the made-up joint's length at the joint OD: pin tong length plus
    box tong length (API Spec 5DP). ``connection`` names the thread (``"NC38"``).
    """

    outer_radius_m: float
    inner_radius_m: float
    length_m: float
    connection: str = ""

    def __post_init__(self) -> None:
        _check_radii("tool_joint", self)
        check_field("tool_joint", self, "length_m", "m", positive=True)


@dataclass(frozen=True)
class PipeUnit:
    """One joint of pipe, the simulator's element and the FSI repeating unit (SI units).

    Parameters
    ----------
    name:
        Catalogue name, e.g. ``"3.5in-13.30-NC38"``.
    body:
        The pipe body between the joints.
    tool_joint:
        The connection (``None`` for a drill collar, whose OD is its body's).
    length_m:
        Unit length (joint to joint), m.
    mass_kg:
        Mass of the unit including its tool joint, kg. Stored as a mass, not per length,
        because the reference file gives 196.8 kg per element and the simulator uses it
        bit for bit; :attr:`mass_per_length_kg_m` divides.
    youngs_modulus_pa:
        Steel's Young's modulus, Pa (paper §2.1.2: 2 × 10¹¹ Pa).
    kind:
        ``"drill pipe"``, ``"heavy-weight drill pipe"`` or ``"drill collar"``.
    """

    name: str
    body: Tube
    tool_joint: ToolJoint | None
    length_m: float
    mass_kg: float
    youngs_modulus_pa: float = 2.0e11
    kind: str = "drill pipe"

    def __post_init__(self) -> None:
        for field, unit in (("length_m", "m"), ("mass_kg", "kg"), ("youngs_modulus_pa", "Pa")):
            check_field("unit", self, field, unit, positive=True)
        joint = self.tool_joint
        if joint is not None and joint.outer_radius_m < self.body.outer_radius_m:
            raise SimulationError(
                f"unit {self.name!r}: tool_joint.outer_radius_m = {joint.outer_radius_m} m "
                f"is below the body's {self.body.outer_radius_m} m; the tool-joint upset "
                "is at least the pipe radius")
        if joint is not None and joint.length_m >= self.length_m:
            raise SimulationError(
                f"unit {self.name!r}: tool_joint.length_m = {joint.length_m} m must be "
                f"shorter than the unit, length_m = {self.length_m} m")

    @property
    def mass_per_length_kg_m(self) -> float:
        """Mass per length including the tool joint, kg/m."""
        return self.mass_kg / self.length_m

    @property
    def outer_radius_m(self) -> float:
        """The unit's largest radius: the tool joint's (the body's for a collar), m."""
        return self.body.outer_radius_m if self.tool_joint is None \
            else self.tool_joint.outer_radius_m

    @property
    def bending_stiffness_n_m2(self) -> float:
        """Pipe-body bending stiffness E·I = E·π(r_o⁴ − r_i⁴)/4, N·m²."""
        ro, ri = self.body.outer_radius_m, self.body.inner_radius_m
        return self.youngs_modulus_pa * math.pi * (ro**4 - ri**4) / 4


@dataclass(frozen=True)
class Wellbore:
    """A rigid circular hole of radius ``radius_m`` (m)."""

    radius_m: float

    def __post_init__(self) -> None:
        check_field("wellbore", self, "radius_m", "m", positive=True)

    def gap_m(self, unit: PipeUnit) -> float:
        """Concentric wall gap at the unit's largest radius (the tool joint), m."""
        return self.radius_m - unit.outer_radius_m

    def check_fits(self, unit: PipeUnit, where: str = "wellbore") -> None:
        """Raise unless the unit fits in the hole with a fluid gap left."""
        check_field(where, self, "radius_m", "m", unit.outer_radius_m, positive=True,
                    why=f"the string must fit in the well: above the largest radius of "
                        f"unit {unit.name!r}")


@dataclass(frozen=True)
class StringSection:
    """``count`` consecutive elements of one unit (drill pipe, heavy-weight pipe, collars),
    in its own ``wellbore`` (None: the string's)."""

    unit: PipeUnit
    count: int
    wellbore: Wellbore | None = None

    def __post_init__(self) -> None:
        check_field("section", self, "count", "", 1, integer=True)


def element_units(sections: Sequence[StringSection]) -> tuple[PipeUnit, ...]:
    """Each element's unit, top to bottom, for a string given as sections."""
    return tuple(s.unit for s in sections for _ in range(int(s.count)))


#: The paper's unit with the API joint radius (module docstring). The bore radius is the
#: reference file's 35.1 mm; the joint bore is the X-95 joint's 2 9/16 in.
PAPER_UNIT = PipeUnit(
    name="3.5in-13.30-NC38",
    body=Tube(outer_radius_m=0.04445, inner_radius_m=0.0351),
    tool_joint=ToolJoint(outer_radius_m=2.5 * INCH_M, inner_radius_m=2.5625 * INCH_M / 2,
                         length_m=(8.0 + 10.5) * INCH_M, connection="NC38"),
    length_m=9.32,
    mass_kg=196.8,
)

#: The same unit as the reference 20-sim file writes it: joint radius 0.06354 m.
REFERENCE_2022_UNIT = dataclasses.replace(
    PAPER_UNIT, name="3.5in-13.30-NC38-file",
    tool_joint=dataclasses.replace(PAPER_UNIT.tool_joint, outer_radius_m=0.06354))

#: The paper's wellbore, r_w = 0.1 m (reference model §Parameters).
PAPER_WELLBORE = Wellbore(radius_m=0.1)

#: Steel density of the catalogue's masses, kg/m³ (API Spec 5DP plain-end weight formula).
STEEL_DENSITY_KG_M3 = 7850.0
#: Length of every catalogue unit, m (the paper's unit, a Range 2 joint).
UNIT_LENGTH_M = 9.32


def _catalogue_unit(name: str, od_in: float, id_in: float, joint: tuple | None,
                    kind: str = "drill pipe") -> PipeUnit:
    """A 9.32 m unit from table values in inches: ``joint`` = (OD, ID, pin + box tong
    length, connection), None for a collar; mass = steel density × steel volume."""
    body = Tube.from_inches(od_in, id_in)
    tool_joint = None
    steel = math.pi * (body.outer_radius_m ** 2 - body.inner_radius_m ** 2) * UNIT_LENGTH_M
    if joint is not None:
        j_od, j_id, tongs, connection = joint
        tool_joint = ToolJoint(j_od * INCH_M / 2, j_id * INCH_M / 2, tongs * INCH_M, connection)
        steel += math.pi * ((tool_joint.outer_radius_m ** 2 - tool_joint.inner_radius_m ** 2)
                            - (body.outer_radius_m ** 2 - body.inner_radius_m ** 2)
                            ) * tool_joint.length_m
    return PipeUnit(name=name, body=body, tool_joint=tool_joint, length_m=UNIT_LENGTH_M,
                    mass_kg=STEEL_DENSITY_KG_M3 * steel, kind=kind)


#: Drill pipe, heavy-weight pipe and collars of the catalogue (module docstring's tables).
API_UNITS: tuple[PipeUnit, ...] = (
    _catalogue_unit("2.875in-10.40-NC31", 2.875, 2.151, (4.125, 2.0, 7 + 9, "NC31")),
    PAPER_UNIT,
    _catalogue_unit("4in-14.00-NC40", 4.0, 3.340, (5.25, 2.6875, 7 + 10, "NC40")),
    _catalogue_unit("4.5in-16.60-NC46", 4.5, 3.826, (6.25, 3.0, 7 + 10, "NC46")),
    _catalogue_unit("5in-19.50-NC50", 5.0, 4.276, (6.625, 3.5, 7 + 10, "NC50")),
    _catalogue_unit("5.5in-21.90-FH", 5.5, 4.778, (7.0, 3.75, 8 + 10, "5 1/2 FH")),
    _catalogue_unit("6.625in-25.20-FH", 6.625, 5.965, (8.0, 5.0, 8 + 11, "6 5/8 FH")),
    _catalogue_unit("5in-HWDP-NC50", 5.0, 3.0, (6.625, 3.0625, 7 + 10, "NC50"),
                    kind="heavy-weight drill pipe"),
    _catalogue_unit("DC-4.75x2-NC35", 4.75, 2.0, None, kind="drill collar"),
    _catalogue_unit("DC-6.5x2.25-NC46", 6.5, 2.25, None, kind="drill collar"),
    _catalogue_unit("DC-8x2.8125-NC56", 8.0, 2.8125, None, kind="drill collar"),
)

#: Units by name: the paper's unit, the file's rounding of it, and the API rows.
CATALOGUE: dict[str, PipeUnit] = {u.name: u for u in (REFERENCE_2022_UNIT, *API_UNITS)}

#: Bit (hole) sizes 6 to 12¼ in as wellbores, by their name in inches.
HOLES: dict[str, Wellbore] = {name: Wellbore(d * INCH_M / 2) for name, d in (
    ("6", 6.0), ("6.75", 6.75), ("7.875", 7.875), ("8.5", 8.5), ("9.875", 9.875),
    ("10.625", 10.625), ("12.25", 12.25))}


def pipe_unit(name: str) -> PipeUnit:
    """The catalogue unit called ``name``.

    >>> pipe_unit("3.5in-13.30-NC38").tool_joint.connection
    'NC38'
    """
    try:
        return CATALOGUE[name]
    except KeyError:
        raise SimulationError(f"pipe unit {name!r} is not in the catalogue; known: "
                              f"{sorted(CATALOGUE)}") from None
