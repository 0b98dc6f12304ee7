"""The one pipe geometry: the paper's unit, the file's rounding, checks, sections."""

import dataclasses
import math

import pytest

from drillstring import SimulationError, StringConfig
from drillstring.cfd.section import paper_pipe_unit
from drillstring.geometry import (
    CATALOGUE,
    HOLES,
    INCH_M,
    PAPER_UNIT,
    PAPER_WELLBORE,
    REFERENCE_2022_UNIT,
    STEEL_DENSITY_KG_M3,
    StringSection,
    ToolJoint,
    Tube,
    element_units,
    pipe_unit,
)


def test_the_paper_unit_is_3_5_in_13_30_drill_pipe_with_an_nc38_joint():
    u = PAPER_UNIT
    # API 5DP: 3½ in 13.30 lb/ft, OD 3.500 in, wall 0.368 in -> ID 2.764 in
    assert 2 * u.body.outer_radius_m == pytest.approx(3.5 * INCH_M, abs=1e-12)
    assert 2 * u.body.inner_radius_m == pytest.approx(2.764 * INCH_M, rel=1e-4)
    # NC38 joint of grade X-95: OD 5 in, ID 2 9/16 in; tong lengths pin 8 in + box 10½ in
    # (API Spec 5DP = GOST 32696-2014 table: 127.0 mm, 65.1 mm, 203.2 mm + 266.7 mm)
    assert 2 * u.tool_joint.outer_radius_m == pytest.approx(0.1270, abs=1e-4)
    assert 2 * u.tool_joint.inner_radius_m == pytest.approx(0.0651, abs=1e-4)
    assert u.tool_joint.length_m == pytest.approx(0.2032 + 0.2667, abs=1e-4)
    # reference model §Parameters: 196.8 kg over 9.32 m, tool joint included
    assert u.mass_per_length_kg_m == pytest.approx(21.1159, abs=1e-4)
    # the concentric gap at the joint is the top of the case study's d_min box, 36.5 mm
    assert PAPER_WELLBORE.gap_m(u) == pytest.approx(0.0365, abs=1e-12)


def test_the_reference_preset_keeps_the_file_radius_and_the_cfd_section_the_api_one():
    # reference model §Parameters: the 20-sim file writes the upset radius as 0.06354 m
    assert StringConfig().geometry.unit is REFERENCE_2022_UNIT
    assert REFERENCE_2022_UNIT.tool_joint.outer_radius_m == 0.06354
    assert paper_pipe_unit().outer_radius_m == PAPER_UNIT.tool_joint.outer_radius_m == 0.0635
    # the two differ in the joint radius only
    assert dataclasses.replace(REFERENCE_2022_UNIT, name=PAPER_UNIT.name,
                               tool_joint=PAPER_UNIT.tool_joint) == PAPER_UNIT


def test_one_geometry_feeds_the_simulator_and_the_cfd_section():
    s, g = paper_pipe_unit(), StringConfig().geometry
    assert s.mass_per_length_kg_m == g.unit.mass_per_length_kg_m
    assert s.bore_radius_m == g.unit.body.inner_radius_m
    assert s.wellbore_radius_m == g.wellbore.radius_m


@pytest.mark.parametrize(("make", "message"), [
    (lambda: Tube(0.04, 0.05), r"tube\.inner_radius_m = 0\.05 m .*bore is inside the wall"),
    (lambda: Tube(0.04, 0.04), r"tube\.inner_radius_m = 0\.04 m equals outer_radius_m"),
    (lambda: ToolJoint(0.06, 0.03, 0.0), r"tool_joint\.length_m = 0\.0 m .* > 0 m"),
    (lambda: dataclasses.replace(PAPER_UNIT, tool_joint=ToolJoint(0.04, 0.03, 0.4)),
     r"tool_joint\.outer_radius_m = 0\.04 m is below the body's 0\.04445 m"),
    (lambda: dataclasses.replace(PAPER_UNIT, length_m=0.3),
     r"tool_joint\.length_m = 0\.4699\d* m must be shorter than the unit"),
    (lambda: StringSection(PAPER_UNIT, 0), r"section\.count = 0 .* integer >= 1"),
    (lambda: pipe_unit("5in-19.50"), r"pipe unit '5in-19\.50' is not in the catalogue"),
])
def test_bad_geometry_is_refused_with_the_field_named(make, message):
    with pytest.raises(SimulationError, match=message):
        make()


def test_a_string_of_sections_gives_each_element_its_unit():
    collar = dataclasses.replace(PAPER_UNIT, name="collar", tool_joint=None,
                                 kind="drill collar", mass_kg=1000.0)
    units = element_units((StringSection(PAPER_UNIT, 3), StringSection(collar, 2)))
    assert [u.name for u in units] == [PAPER_UNIT.name] * 3 + ["collar"] * 2
    assert units[-1].outer_radius_m == PAPER_UNIT.body.outer_radius_m  # a collar has no upset
    assert {PAPER_UNIT.name, REFERENCE_2022_UNIT.name} <= set(CATALOGUE)


@pytest.mark.parametrize(("name", "od", "id_", "joint_od", "joint_id", "tongs_mm", "pe_kg_m"), [
    # API Spec 5DP / GOST 32696-2014 (drill_pipes_data.json): body OD, ID (in), X-95 joint
    # OD, ID (in), pin + box tong length (mm), plain-end mass m_pe (kg/m)
    ("2.875in-10.40-NC31", 2.875, 2.151, 4.125, 2.0, 177.8 + 228.6, 14.47),
    ("3.5in-13.30-NC38", 3.5, 2.764, 5.0, 2.5625, 203.2 + 266.7, 18.34),
    ("4in-14.00-NC40", 4.0, 3.340, 5.25, 2.6875, 177.8 + 254.0, 19.27),
    ("4.5in-16.60-NC46", 4.5, 3.826, 6.25, 3.0, 177.8 + 254.0, 22.32),
    ("5in-19.50-NC50", 5.0, 4.276, 6.625, 3.5, 177.8 + 254.0, 26.70),
    ("5.5in-21.90-FH", 5.5, 4.778, 7.0, 3.75, 203.2 + 254.0, 29.52),
    ("6.625in-25.20-FH", 6.625, 5.965, 8.0, 5.0, 203.2 + 279.4, 33.04),
])
def test_the_catalogue_drill_pipe_rows_are_the_api_table(name, od, id_, joint_od, joint_id,
                                                        tongs_mm, pe_kg_m):
    u = pipe_unit(name)
    assert 2 * u.body.outer_radius_m == pytest.approx(od * INCH_M, rel=1e-4)
    assert 2 * u.tool_joint.outer_radius_m == pytest.approx(joint_od * INCH_M, rel=1e-4)
    assert 2 * u.tool_joint.inner_radius_m == pytest.approx(joint_id * INCH_M, rel=1e-3)
    assert u.tool_joint.length_m * 1e3 == pytest.approx(tongs_mm, abs=0.1)
    # the body's steel per length at 7850 kg/m³ is the table's plain-end mass (±0.2 %;
    # the 3½ in row carries the file's 35.1 mm bore)
    body = u.body
    steel = STEEL_DENSITY_KG_M3 * math.pi * (body.outer_radius_m ** 2 - body.inner_radius_m ** 2)
    assert steel == pytest.approx(pe_kg_m, rel=2e-3)
    assert u.length_m == 9.32 and u.kind == "drill pipe"


def test_collars_have_no_joint_and_the_holes_are_bit_sizes():
    collars = [u for u in CATALOGUE.values() if u.kind == "drill collar"]
    # API Spec 7-1 drill collar numbers NC35-47, NC46-65, NC56-80: OD 4.75, 6.5, 8 in
    assert sorted(round(2 * u.body.outer_radius_m / INCH_M, 3) for u in collars) == [4.75, 6.5,
                                                                                    8.0]
    assert all(u.tool_joint is None for u in collars)
    # 8 in × 2 13/16 in collar: ≈ 150 lb/ft (API approximate weight) = 223 kg/m
    assert pipe_unit("DC-8x2.8125-NC56").mass_per_length_kg_m == pytest.approx(223.1, abs=0.5)
    assert [round(2 * w.radius_m / INCH_M, 3) for w in HOLES.values()] == [
        6.0, 6.75, 7.875, 8.5, 9.875, 10.625, 12.25]
    # every drill-pipe row fits the smallest hole it is run in: 2⅞ in in 6 in
    HOLES["6"].check_fits(pipe_unit("2.875in-10.40-NC31"))
