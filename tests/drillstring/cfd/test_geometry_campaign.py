"""The geometry campaign's design: realisable sections, the held-out pair kept out, resumable."""

import pandas as pd
import pytest

from drillstring.cfd.case import read_record
from drillstring.cfd.folder import Campaign
from drillstring.cfd.geometry_campaign import (
    HELD_OUT,
    TRAINING,
    candidates,
    choose,
    unit_model,
    write_campaign,
)
from drillstring.cfd.groups import section_groups


def test_the_held_out_pair_and_its_sections_are_not_in_the_campaign():
    assert HELD_OUT not in TRAINING
    held = unit_model(*HELD_OUT)
    sections = {(round(p.outer_radius_m, 6), round(held.wellbore_radius_m, 6))
                for p in held.parts}
    for combo in TRAINING:
        u = unit_model(*combo)
        assert not sections & {(round(p.outer_radius_m, 6), round(u.wellbore_radius_m, 6))
                               for p in u.parts}


@pytest.fixture(scope="module")
def pool():
    return candidates(3, seed=5, combos=TRAINING[:3])


def test_candidates_carry_their_groups_and_the_unit_s_forcing(pool):
    assert set(pool["part"]) == {"body", "joint"}
    for r in pool.itertuples(index=False):
        g = section_groups(a=r.a, b=r.b, e=r.e, amplitude=r.amplitude, frequency=r.frequency,
                           rho=r.rho, tau=r.tau, kappa=r.kappa, n=r.n, v=r.v)
        assert g.factors() == pytest.approx({k: getattr(r, k) for k in g.factors()})
        # the paper's impulse never pushes a part beyond 0.4 of its gap (resonance.amplitudes)
        assert r.amplitude <= 0.4 * r.dmin * 1e-3 + 1e-12
        assert 0.5 < r.frequency < 12.0                     # Hz: a 9.32 m unit, wet


def test_the_design_takes_distinct_candidates_and_a_campaign_grows(pool, tmp_path):
    chosen = choose(pool, 6, model="linear", seed=1).assign(role="design")
    assert len(chosen.drop_duplicates(["unit", "part", "unit_dmin", "tau", "kappa"])) == 6
    folder = write_campaign(chosen.iloc[:4], tmp_path / "camp")
    rec = read_record(folder / "cases" / "run001")
    assert rec["numerics"]["cells_around"] == 96 and rec["numerics"]["steps_per_period"] == 200
    write_campaign(chosen, folder)                       # two more rows, the four kept
    runs = Campaign.open(folder).runs
    assert runs["run"].tolist() == ["1", "2", "3", "4", "5", "6"]   # run ids are text
    assert runs.iloc[:4]["unit_dmin"].tolist() == pytest.approx(
        chosen.iloc[:4]["unit_dmin"].tolist())
    assert isinstance(runs, pd.DataFrame) and Campaign.open(folder).sheet.unit("dmin") == "mm"


def test_the_held_out_runs_ship_as_a_trace_set_of_their_unit_records(tmp_path):
    import json

    import pandas as pd

    from drillstring.cfd.coefficient_pipeline import _export_heldout, shipped_folders
    from drillstring.cfd.heldout import design
    from rsm.design.runsheet import RunSheet

    out = shipped_folders(tmp_path / "coefficient_models")
    assert out["campaign"].name == "coefficient_models_campaign"
    assert out["heldout"].name == "coefficient_models_heldout"
    work = tmp_path / "heldout"
    (work / "cases" / "run001").mkdir(parents=True)
    design().to_csv(work / "runs.csv", index=False)
    record = {"result": {"state": "failed", "error": "no wet frequency"}}
    (work / "cases" / "run001" / "unit.json").write_text(json.dumps(record))
    _export_heldout(work, out["heldout"])
    sheet = RunSheet.read(out["heldout"] / "runs.csv")
    assert sheet.units["dmin"] == "mm" and sheet.units["kappa"] == "Pa*s^n"
    assert sheet.frame["trace"].iloc[0] == "cases/run001/unit.json"
    assert len(sheet.frame) == len(pd.read_csv(work / "runs.csv")) == 9
    assert json.loads((out["heldout"] / "cases/run001/unit.json").read_text()) == record
