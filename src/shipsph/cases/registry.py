"""The case registry and the loading of case files."""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path

from shipsph import memory
from shipsph.cases import breaking, channel, dambreak, flare3d, hulls, tanks, towing, wavemaker
from shipsph.config import Config, ConfigError, apply_mapping, apply_overrides, read_toml

_CASES = {**tanks.CASES, **dambreak.CASES, **hulls.CASES, **channel.CASES, **towing.CASES, **wavemaker.CASES, **breaking.CASES,
          **flare3d.CASES}


def list_cases() -> dict[str, str]:
    """name -> one-line description."""
    return {name: desc for name, (_, _, desc) in sorted(_CASES.items())}


def default_config(name: str) -> Config:
    if name not in _CASES:
        import difflib

        close = difflib.get_close_matches(name, _CASES, n=1)
        hint = f" Did you mean '{close[0]}'?" if close else ""
        raise ConfigError(f"unknown case {name!r}.{hint} Built-in cases: {', '.join(sorted(_CASES))}.")
    return _CASES[name][1]()


def load_config(case_or_file: str, overrides=()) -> Config:
    """A built-in case name or a TOML file (whose top-level ``case`` key names the case)."""
    if case_or_file.endswith(".toml") or Path(case_or_file).suffix == ".toml":
        path = Path(case_or_file)
        data = read_toml(path)
        if "case" not in data:
            raise ConfigError(f"{path}: missing top-level key 'case' (one of {', '.join(sorted(_CASES))}).")
        if not isinstance(data["case"], str):
            raise ConfigError(f"{path}: case = {data['case']!r}: expected a case name string.")
        cfg = apply_mapping(default_config(data["case"]), data, str(path))
    else:
        cfg = default_config(case_or_file)
    return apply_overrides(cfg, overrides)


def build(case_or_config, overrides=()):
    """Build the Simulation for a case name, a TOML path or a Config."""
    cfg = case_or_config if isinstance(case_or_config, Config) else load_config(case_or_config, overrides)
    if isinstance(case_or_config, Config) and overrides:
        cfg = apply_overrides(cfg, overrides)
    try:
        return _CASES[cfg.case][0](cfg)
    except memory.TooLarge as exc:
        raise too_large(cfg, exc) from None


def too_large(cfg: Config, exc: memory.TooLarge) -> ConfigError:
    """The refusal of a case the machine cannot hold, naming the keys that set its size."""
    keys = [f"geometry.{f.name} = {getattr(cfg.geometry, f.name)}" for f in fields(cfg.geometry)
            if f.name.endswith("_over_dx")]
    by = f" (the resolution is set by {', '.join(keys)})" if keys else ""
    return ConfigError(f"case {cfg.case!r}: {exc}{by}. Lower the resolution, run on more nodes with MPI, "
                       "or add --force to `shipsph run` to try anyway.")
