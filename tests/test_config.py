"""Case files, overrides and the errors users see."""

from __future__ import annotations

import pytest

from shipsph.cases import default_config, list_cases, load_config
from shipsph.config import ConfigError, parse_override

REQUIRED_CASES = {"hydrostatic2d", "hydrostatic3d", "dambreak2d", "dambreak3d", "standingwave2d"}


def test_builtin_cases_are_registered():
    assert REQUIRED_CASES <= set(list_cases())


def test_override_parsing_types():
    assert parse_override("numerics.cfl=1.0") == ("numerics", "cfl", 1.0)
    assert parse_override("numerics.gamma=false") == ("numerics", "gamma", False)
    assert parse_override("numerics.kernel=wendland") == ("numerics", "kernel", "wendland")
    assert parse_override('numerics.kernel="wendland"') == ("numerics", "kernel", "wendland")
    cfg = load_config("dambreak2d", ["geometry.a_over_dx=40", "numerics.cfl=1", "run.t_end=0.5"])
    assert cfg.geometry.a_over_dx == 40 and cfg.numerics.cfl == 1.0 and cfg.run.t_end == 0.5


def test_toml_round_trip(tmp_path):
    cfg = load_config("standingwave2d", ["numerics.alpha=0.03"])
    path = tmp_path / "case.toml"
    path.write_text(cfg.to_toml())
    again = load_config(str(path))
    assert again == cfg and again.digest() == cfg.digest()


BAD = [
    (["numerics.cfll=1"], "numerics.cfll: unknown key. Did you mean 'cfl'?"),
    (["numerics.cfl=fast"], "numerics.cfl = 'fast': expected a number"),
    (["numerics.cfl=-1"], "numerics.cfl = -1.0: expected a value > 0.0"),
    (["numerics.kernel=cubic"], "expected one of 'gaussian', 'wendland'"),
    (["numerics.gamma=1"], "numerics.gamma = 1: expected true or false"),
    (["geometry.a_over_dx=2.5"], "geometry.a_over_dx = 2.5: expected an integer"),
    (["geometry.a_over_dx=2"], "expected a value >= 4"),
    (["geometry.a=-0.1"], "geometry.a = -0.1: expected a value > 0.0 m"),
    (["numerics"], "expected section.key=value"),
    (["a.b.c=1"], "with one dot"),
    (["solver.cfl=1"], "unknown section [solver]"),
    (["run.t_end=0"], "run.t_end = 0.0: expected a value > 0.0 s"),
    (["numerics.delta=2"], "numerics.delta = 2.0: expected a value <= 1.0"),
]


@pytest.mark.parametrize("overrides,message", BAD)
def test_bad_overrides_are_rejected_with_a_clear_message(overrides, message):
    with pytest.raises(ConfigError) as err:
        load_config("dambreak2d", overrides)
    assert message in str(err.value)


def test_bad_case_files(tmp_path):
    with pytest.raises(ConfigError, match="case file not found"):
        load_config(str(tmp_path / "missing.toml"))
    bad = tmp_path / "bad.toml"
    bad.write_text("case = 'dambreak2d'\n[numerics\ncfl = 1\n")
    with pytest.raises(ConfigError, match="TOML syntax error"):
        load_config(str(bad))
    nocase = tmp_path / "nocase.toml"
    nocase.write_text("[numerics]\ncfl = 1.0\n")
    with pytest.raises(ConfigError, match="missing top-level key 'case'"):
        load_config(str(nocase))
    typo = tmp_path / "typo.toml"
    typo.write_text("case = 'dambreak2d'\n[geometry]\na_over_dxx = 10\n")
    with pytest.raises(ConfigError, match=r"typo.toml: geometry.a_over_dxx: unknown key. Did you mean 'a_over_dx'"):
        load_config(str(typo))
    with pytest.raises(ConfigError, match="unknown case 'dambrake2d'. Did you mean 'dambreak2d'"):
        default_config("dambrake2d")


def test_inconsistent_geometry_is_rejected_before_running():
    from shipsph import cases

    with pytest.raises(ConfigError, match="wall_height"):
        cases.build("hydrostatic2d", ["geometry.wall_height=0.5"])
    with pytest.raises(ConfigError, match="smaller than two particle spacings"):
        cases.build("hydrostatic2d", ["geometry.length=0.05"])
