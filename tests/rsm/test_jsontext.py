"""One canonical JSON (rsm.jsontext): the hashes drillrsm has published do not move."""

import hashlib
import json

import pytest

from drillstring import presets
from drillstring.sweeps import config_key
from rsm import datasets
from rsm.jsontext import canonical_json
from rsm.model import ResponseModel


@pytest.mark.parametrize(("name", "sha"), [
    # data_hash() of the bundled published models as printed by drillrsm before the
    # canonicaliser was shared (main at 000a8b7); generated code and FMUs carry these.
    ("zeta_eq6", "bcaf8cae90f08ef0bfac166e126a2f84ddaf7ca2762c109e56e55e14ad15345d"),
    ("drag_eq7", "240f5180ff34e2f99024248a4b27337be9bdd11f2e06c67a83f9ac94992e071f"),
])
def test_shipped_model_hashes_are_unchanged(name, sha):
    m = ResponseModel.load(datasets.path(f"models/{name}"))
    assert m.data_hash() == sha
    # independently: the standard library's sorted JSON with its default separators
    text = json.dumps(m.to_dict(), sort_keys=True)
    assert hashlib.sha256(text.encode()).hexdigest() == sha


def test_sweep_keys_are_unchanged():
    # config_key of the reference preset with Eq. 6/7: a resumed sweep store finds its
    # finished points by this key. Changed once on purpose (issue 19): the geometry became
    # drillstring.geometry's PipeUnit + Wellbore (was 28dfc8fc…4389f4a8 at main 000a8b7),
    # so a store written before recomputes its points rather than mixing configs; and once
    # more (issue 21): the fluid force's options (models.added_mass, zeta_convention,
    # strip_rotation, coefficient_frequency, coefficient_amplitude; geometry.sections) joined
    # the config (was 9fe9de49…b220224).
    cfg = presets.reference_2022(damping="eq6", drag="eq7")
    assert config_key(cfg) == "e36cdbabe2f479b22449984362897a6a82131b14d4387fb61ffd5daf9ade372a"
    assert canonical_json(cfg.to_dict()) == json.dumps(cfg.to_dict(), sort_keys=True,
                                                       separators=(",", ":"))


def test_nan_is_refused():
    with pytest.raises(ValueError, match="JSON compliant"):
        canonical_json({"x": float("nan")})
