"""The public names: rsm.fit is the function even though rsm/fit/ is a package."""

import importlib

import rsm


def test_rsm_fit_is_the_function_after_submodule_imports():
    for name in ("ols", "anova", "selection", "result", "boxcox", "summary"):
        importlib.import_module(f"rsm.fit.{name}")
    assert callable(rsm.fit) and rsm.fit.__name__ == "fit"
    assert rsm.FitResult.__name__ == "FitResult"
    assert callable(rsm.box_cox) and callable(rsm.load_model)
