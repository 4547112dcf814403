"""examples/optimise_blade.py, a small version: two SLSQP iterations lower
the objective and write the before/after plot."""

import importlib.util

import pytest

from conftest import ROOT

pytest.importorskip("openmdao")
pytest.importorskip("matplotlib")


def test_optimise_blade_small(tmp_path):
    spec = importlib.util.spec_from_file_location("optimise_blade", ROOT / "examples" / "optimise_blade.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    plot = tmp_path / "opt.png"
    r = mod.main(["--maxiter", "2", "--plot", str(plot)])
    assert r["after"]["root_1p"] < r["before"]["root_1p"]
    assert plot.stat().st_size > 10_000
