"""`shipsph check` sizes a case without building it at its resolution (cases/size.py)."""

from __future__ import annotations

import json

import pytest

from shipsph import cases
from shipsph.cases import size as sz
from shipsph.cli.main import main
from shipsph.config import apply_overrides


def _cfg(case, *overrides):
    return apply_overrides(cases.load_config(case), list(overrides))


def test_a_case_within_the_exact_limit_is_built_and_counted():
    cfg = _cfg("hydrostatic3d", "geometry.depth_over_dx=12", "geometry.layered=true")
    s = sz.size(cfg)
    m = cases.build(apply_overrides(cfg, ["startup.pack_iterations=0"])).model
    assert s.estimated_from is None
    assert (s.particles, s.wall_elements) == (m.store.n, m.walls.n)


@pytest.mark.parametrize("case, overrides, particles, step", [
    ("dambreak3d", ["geometry.a_over_dx=30"], 0.01, 0.05),
    ("towing", ["geometry.draft_over_dx=5"], 0.01, 0.05),
    ("towing", ["geometry.draft_over_dx=5", "geometry.layered=true"], 0.03, 0.05),
])
def test_an_extrapolated_size_is_close_to_the_built_one(monkeypatch, case, overrides, particles, step):
    """Tolerances: the accuracy measured on every 3D case (cases/size.py), with the builds
    of the fit made smaller here (FIT_PARTICLES) so the test is quick."""
    monkeypatch.setattr(sz, "EXACT_PARTICLES", 0)
    monkeypatch.setattr(sz, "FIT_PARTICLES", 25_000)
    cfg = _cfg(case, *overrides)
    est, built = sz.size(cfg), sz.counted(cfg)
    assert est.estimated_from is not None and max(est.estimated_from) < getattr(cfg.geometry, sz.resolution_key(cfg))
    assert est.particles == pytest.approx(built.particles, rel=particles)
    assert est.coarse_fluid == pytest.approx(built.coarse_fluid, rel=particles)
    assert est.wall_elements == pytest.approx(built.wall_elements, rel=0.10)
    assert est.dt == pytest.approx(built.dt, rel=1e-12)
    assert est.step_seconds(2) == pytest.approx(built.step_seconds(2), rel=step)


def test_check_at_any_resolution_builds_only_small_cases(monkeypatch, capsys):
    """The reported defect: `check` at a resolution the machine cannot hold had not answered
    after 60 s. It now builds at most four small cases (uniform and layered), whatever the size."""
    built = []
    counted = sz.counted

    def spy(cfg):
        s = counted(cfg)
        built.append(s.particles)
        return s

    monkeypatch.setattr(sz, "counted", spy)
    assert main(["check", "towing", "--set", "geometry.draft_over_dx=1000000000"]) == 2
    out = json.loads(capsys.readouterr().out)
    assert out["particles"] > 1e29 and "estimated" in out["counts"] and "layered" in out
    assert out["layered"]["particles"] < 0.4 * out["particles"]
    # the larger build has about FIT_PARTICLES (here T/dx = 3, the first above the probe's 2)
    assert len(built) <= 4 and max(built) < 1.5 * sz.FIT_PARTICLES


def test_the_make_run_case_file_is_valid_and_small(capsys):
    """`make run` runs examples/towing_quick.toml: it must load, and stay the 10-minute preset."""
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "towing_quick.toml"
    assert main(["check", str(path)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["case"] == "towing" and out["particles"] == 22_996  # T/dx = 2, built and counted
    # on the 2 threads of the machine it was measured on (a test worker may have one)
    assert out["steps"] * sz.size(cases.load_config(str(path))).step_seconds(2) < 600
