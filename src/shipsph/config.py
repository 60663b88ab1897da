"""Case configuration: frozen dataclasses <- TOML (tomllib) + dotted overrides.

A configuration has four sections: ``geometry`` (the case's own physical parameters,
a dataclass per case), ``numerics``, ``startup`` and ``run``. Every field documents its
meaning, unit and admissible range through ``spec(...)`` metadata; the loader rejects
unknown keys (with a close-match suggestion), wrong types and out-of-range values with a
``ConfigError`` naming the file, key, value and what was expected.
"""

from __future__ import annotations

import dataclasses
import difflib
import hashlib
import json
import math
import tomllib
from dataclasses import dataclass, field, fields, is_dataclass, replace
from pathlib import Path
from typing import Any


class ConfigError(ValueError):
    """A user mistake in a case file or override: the message says what to change."""


def spec(default, doc: str, unit: str = "-", *, gt=None, ge=None, le=None, lt=None, choices=None):
    """A dataclass field with documentation and a range."""
    return field(default=default, metadata=dict(doc=doc, unit=unit, gt=gt, ge=ge, le=le, lt=lt, choices=choices))


@dataclass(frozen=True)
class NumericsConfig:
    kernel: str = spec("gaussian", "smoothing kernel", choices=("gaussian", "wendland"))
    h_over_dx: float = spec(1.33, "smoothing length over particle spacing (1.33: 266 neighbours in 3D with the Gaussian; use 2.0 for Wendland)", gt=0.5, le=4.0)
    cfl: float = spec(1.5, "acoustic Courant number, dt = cfl h/c0 with the Gaussian-equivalent h = R/3", gt=0.0)
    delta: float = spec(0.1, "delta-SPH density-diffusion coefficient", ge=0.0, le=1.0)
    alpha: float = spec(0.02, "artificial-viscosity coefficient (nu = alpha h c0 / (2(d+2)))", ge=0.0, le=1.0)
    c0_factor: float = spec(10.0, "speed of sound over the case's reference velocity (sqrt(g H) or the flow speed)", gt=1.0)
    gamma: bool = spec(True, "divide grad p by the geometric wall gamma (METHOD 2.4 R1); false = the seed as written")
    clamp: bool = spec(True, "normal-only wall clamp after each step (METHOD 2.4 R2)")
    clamp_distance: float = spec(0.25, "clamp distance from the wall", "dx", gt=0.0, lt=1.0)
    visibility: float = spec(0.0, "R3 element visibility: ignore wall elements whose plane lies more than this behind the particle (thin bodies; 0: off, every element in the support counts, which keeps the boundary integral consistent at convex edges)", "dx", ge=0.0)
    centre_plane_blocking: bool = spec(False, "R3 for half hulls: a partner whose segment crosses the symmetry plane inside the hull's centre-plane profile (a particle's image seen through the keel, stem or stern) becomes a ghost with the particle's own pressure (hydrostatically extrapolated) and its image's velocity, and the far-side wall elements see the ghosts' flux: nothing of another particle crosses the hull. Off by default: at rest it is no better than keeping the pairs (hullstatic T/dx = 4, max|u| near the hull 0.0131 against 0.0123 m/s at 0.6 s), and in the towing stream it is worse (T/dx = 3: 36x the clamp events, the hull's lift 0.84 of its buoyancy; validation/README.md). The wall clamp ignores far-side elements either way")
    far_side_pressure: str = spec("image", "half domains: the normal velocity in the wall pressure (seed eq. 10) of a hull element behind the symmetry plane, which a particle sees where the hull is thinner than the support (stem, stern, keel). 'image' (default) takes the particle's image's, (u, -v, w): the water that wets that face. 'own' takes the particle's own, as the seed writes it for every element; beside a thin bow that reads the stream's approach to the near face, doubled, as an impact on the far face (rho c0 2 U sin(theta), several rho U^2), which held the water back at the stem: the Wigley's wave profile on the hull was 2-4x the ITTC experiment's at the bow (T/dx = 2 and 3: RMS from the experiment 0.084 and 0.091 with 'own', 0.018 and 0.020 with 'image'; validation/README.md)", choices=("image", "own"))
    inflow_relaxation_rate: float = spec(10.0, "channels: damping rate of the vertical velocity at the inflow end of the relaxation zone (geometry.inflow_relaxation), falling smoothly to 0 along it; it lets the free-surface layer coming out of the exact hydrostatic buffer settle without radiating a stationary wave (0: off)", "sqrt(g/H)", ge=0.0)
    wall_impedance: str = spec("element", "the impedance part rho c0 (u_i - u_k).n_k of the wall pressure (seed eq. 10). 'element': the seed's, every element's own normal; along a curved wall it reads water moving along the wall as an approach to the elements ahead and a retreat from those behind, a friction of first order in dx. 'filtered': the same sum kept only along the strong eigendirections of the walls' normal tensor sum_k n_k n_k^T W_ik S_k (boundaries.normal_flux.IMPEDANCE_FILTER): unchanged on flat walls, in corners and along a thin plate, without the friction along a gently curved hull; the towing case's default (validation/README.md)", choices=("element", "filtered"))
    precision: str = spec("mixed", "floating point of the fluid passes: 'mixed' (pair geometry, kernel and per-strip partial sums in float32 from local-origin offsets, every particle total and the state in float64; 1.4x faster passes) or 'double' (float64 throughout)", choices=("mixed", "double"))
    layer_ratio: str = spec("3:2", "coarse over fine spacing of a layered lattice (geometry.layered): '3:2' (the seed's; coarse h/dx = 0.89) or '4:3' (coarse h/dx = 1.0)", choices=("3:2", "4:3"))
    skin: float = spec(0.2, "neighbour-list skin as a fraction of the support radius", gt=0.0, le=1.0)
    threads: int = spec(0, "compute threads (0: all cores)", ge=0)


@dataclass(frozen=True)
class StartupConfig:
    ramp_time: float = spec(0.0, "gravity ramp g(t) = g (1 - cos(pi t/t_r))/2 over this time (0: off)", "s", ge=0.0)
    damping_time: float = spec(0.0, "apply velocity damping u <- u (1 - zeta dt) until this time (0: off)", "s", ge=0.0)
    damping_rate: float = spec(0.0, "damping rate zeta", "1/s", ge=0.0)
    pack_iterations: int = spec(0, "particle-packing sweeps before the run (Colagrossi et al. 2012): relax the lattice until its zeroth-order consistency E_i ~ 0 next to walls (0: off; the still-water tanks default to 60, hullstatic to 100, towing to 30)", ge=0)
    pack_jitter: float = spec(0.0, "shift the lattice by a fixed pseudo-random amount, uniform in +- this per component, before packing (not the first layer beside a wall, not the top layer's height): a simple cubic lattice in still water slowly shears layer against layer (the still-water tanks default to 0.1, hullstatic to 0.15)", "dx", ge=0.0, le=0.5)


@dataclass(frozen=True)
class RunConfig:
    t_end: float = spec(1.0, "simulated end time", "s", gt=0.0)
    output_interval: float = spec(0.1, "interval between diagnostics rows and snapshots", "s", gt=0.0)
    snapshot_every: int = spec(1, "write a particle snapshot every this many outputs (0: first and last only)", ge=0)
    max_steps: int = spec(0, "stop after this many steps (0: no limit)", ge=0)
    progress: bool = spec(True, "progress bar on a terminal (log rows otherwise)")
    output_format: str = spec("vtkhdf", "particle snapshot format: VTKHDF (.vtkhdf + .series) or the VTU + PVD fallback", choices=("vtkhdf", "vtu"))
    checkpoint_every: int = spec(0, "write a checkpoint every this many steps (0: off)", ge=0)
    checkpoint_interval: float = spec(1800.0, "write a checkpoint every this much wall-clock time (0: off); one is also written at the end and on SIGINT/SIGTERM", "s", ge=0.0)
    checkpoints_kept: int = spec(2, "number of newest checkpoints kept in OUT/checkpoints", ge=1)
    balance_every: int = spec(50, "MPI: call the diffusive load balancer every this many steps (0: never)", ge=0)
    balance_threshold: float = spec(0.1, "MPI: rebalance when a rank's load exceeds the mean by this fraction", gt=0.0)
    balance_by: str = spec("time", "MPI: the load the balancer evens out: measured compute time or particle count", choices=("time", "particles"))


@dataclass(frozen=True)
class Config:
    case: str
    geometry: Any
    numerics: NumericsConfig = NumericsConfig()
    startup: StartupConfig = StartupConfig()
    run: RunConfig = RunConfig()

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    def digest(self) -> str:
        return hashlib.sha256(json.dumps(self.to_dict(), sort_keys=True).encode()).hexdigest()[:16]

    def problem_digest(self) -> str:
        """Hash of what defines the physical problem (case, geometry, start-up): a checkpoint
        resumes only under the same problem digest ([numerics] and [run] may change)."""
        d = {k: v for k, v in self.to_dict().items() if k not in ("numerics", "run")}
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]

    def to_toml(self) -> str:
        lines = [f'case = "{self.case}"', ""]
        for sec in ("geometry", "numerics", "startup", "run"):
            lines.append(f"[{sec}]")
            for f in fields(getattr(self, sec)):
                lines.append(f"{f.name} = {_toml_value(getattr(getattr(self, sec), f.name))}")
            lines.append("")
        return "\n".join(lines)


SECTIONS = ("geometry", "numerics", "startup", "run")


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _suggest(name: str, options) -> str:
    close = difflib.get_close_matches(name, list(options), n=1)
    return f" Did you mean '{close[0]}'?" if close else f" Valid keys: {', '.join(sorted(options))}."


def _coerce(where: str, f: dataclasses.Field, value):
    """Check type and range of one value for field f."""
    t = f.type if isinstance(f.type, type) else {"float": float, "int": int, "bool": bool, "str": str}.get(str(f.type))
    if t is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where} = {value!r}: expected a number.")
        value = float(value)
        if not math.isfinite(value):
            raise ConfigError(f"{where} = {value!r}: expected a finite number.")
    elif t is int:
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                raise ConfigError(f"{where} = {value!r}: expected an integer.")
    elif t is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where} = {value!r}: expected true or false.")
    elif t is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where} = {value!r}: expected a string.")
    m = f.metadata
    unit = f" {m['unit']}" if m.get("unit", "-") != "-" else ""
    if m.get("choices") and value not in m["choices"]:
        raise ConfigError(f"{where} = {value!r}: expected one of {', '.join(map(repr, m['choices']))}.")
    for key, ok, word in (("gt", lambda a, b: a > b, ">"), ("ge", lambda a, b: a >= b, ">="),
                          ("lt", lambda a, b: a < b, "<"), ("le", lambda a, b: a <= b, "<=")):
        bound = m.get(key)
        if bound is not None and not ok(value, bound):
            raise ConfigError(f"{where} = {value!r}: expected a value {word} {bound}{unit}.")
    return value


def _apply(where: str, obj, values: dict):
    if not isinstance(values, dict):
        raise ConfigError(f"{where}: expected a table of keys, got {values!r}.")
    known = {f.name: f for f in fields(obj)}
    changes = {}
    for key, value in values.items():
        if key not in known:
            raise ConfigError(f"{where}.{key}: unknown key.{_suggest(key, known)}")
        changes[key] = _coerce(f"{where}.{key}", known[key], value)
    return replace(obj, **changes)


def apply_mapping(cfg: Config, data: dict, source: str) -> Config:
    """Apply a parsed TOML mapping (sections) to ``cfg``."""
    for key, value in data.items():
        if key == "case":
            if value != cfg.case:
                raise ConfigError(f"{source}: case = {value!r} does not match the case being built ({cfg.case!r}).")
            continue
        if key not in SECTIONS:
            raise ConfigError(f"{source}: unknown section [{key}].{_suggest(key, SECTIONS + ('case',))}")
        cfg = replace(cfg, **{key: _apply(f"{source}: {key}", getattr(cfg, key), value)})
    return cfg


def parse_override(text: str):
    """'section.key=value' -> (section, key, value) with the value parsed as TOML
    (bare words are taken as strings)."""
    if "=" not in text:
        raise ConfigError(f"--set {text!r}: expected section.key=value (for example numerics.cfl=1.0).")
    path, raw = text.split("=", 1)
    parts = path.strip().split(".")
    if len(parts) != 2 or not all(parts):
        raise ConfigError(f"--set {text!r}: expected section.key=value with one dot (for example run.t_end=2.0).")
    raw = raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return parts[0], parts[1], value


def apply_overrides(cfg: Config, overrides) -> Config:
    for text in overrides or ():
        sec, key, value = parse_override(text)
        cfg = apply_mapping(cfg, {sec: {key: value}}, "--set")
    return cfg


def read_toml(path: Path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: case file not found.")
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: TOML syntax error: {exc}.") from None
    except UnicodeDecodeError as exc:  # tomllib decodes UTF-8 itself: a binary file ends here
        raise ConfigError(f"{path}: not a text case file (byte {exc.start} is not UTF-8); a case file is TOML "
                          "text, for example the case.toml a run writes into its output folder.") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the case file ({exc.strerror or exc}).") from None


def describe(obj_cls) -> list[tuple[str, str, str, str]]:
    """(key, default, unit, doc) rows of a config dataclass, for the README and `check`."""
    rows = []
    for f in fields(obj_cls):
        default = f.default if f.default is not dataclasses.MISSING else ""
        rows.append((f.name, _toml_value(default), f.metadata.get("unit", "-"), f.metadata.get("doc", "")))
    return rows


def is_config_section(obj) -> bool:
    return is_dataclass(obj)
