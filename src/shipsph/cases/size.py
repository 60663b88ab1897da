"""What a case holds and costs, for ``shipsph check``, in under 2 s at any resolution.

Every case has one resolution key (``geometry.*_over_dx``: a length of the case over dx, so
dx is proportional to 1/n). Up to ``EXACT_PARTICLES`` the case is built (unpacked: packing
moves particles by a fraction of dx and changes no count) and counted. Beyond that the counts
are extrapolated from two builds at lower resolutions n_a < n_b by the first two terms of
their expansion in n: a count of particles in a d-dimensional region grows as
a n^d + b n^(d-1) (volume and surface), a count of wall elements or of particles near a wall
as a n^(d-1) + b n^(d-2), and dt is proportional to dx. The builders themselves are measured,
so the estimate follows any geometry, STL hulls included, and cannot drift from what ``run``
builds; the surface term absorbs the lattice's rounding of lengths to whole dx.

A layered lattice (METHOD 6) cannot be extrapolated so: its interface is lowered onto a grid
of 3 dx, so at the few dx of a cheap build the fine layer's thickness is mostly rounding. Its
counts are the uniform lattice's at the same n, split at the interface the case places at that
n (``Layers.placement``): the uniform particles above it stay, those below are thinned by the
ratio of the volumes.

Accuracy against the built counts, measured on every 3D case at 1.3-4x the resolution of the
builds (session 12; tests/test_size.py checks three): particles within 4 % (the worst, the
Wigley in a tank, whose fill at a few dx is rough; the towing case at its default 0.05 %; tanks,
channels and the pressure patch within 1 %; layered lattices split from the uniform one 0.7-3.6 %),
wall elements within 10 % (a face's refinement into k x k elements is a step function of dx),
particles near a wall within 25 % (their layer is most of a coarse build), the estimated step
time within 5 % (layered 16 % on the pressure patch, whose near-wall layer is most of its depth).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

import numpy as np

from shipsph import memory
from shipsph.config import Config, ConfigError, apply_overrides
from shipsph.geometry.lattice import Layers
from shipsph.particles import FLUID
from shipsph.physics import time_step
from shipsph.simulation.cost import coarse_particles, near_wall_mask, step_seconds_of

#: cases up to this many particles are built and counted exactly (a probe build decides)
EXACT_PARTICLES = 100_000
#: the larger of the two builds an extrapolation starts from
FIT_PARTICLES = 60_000


@dataclass(frozen=True)
class Size:
    """The counts of one case at one resolution n; ``estimated_from``: the two resolutions an
    extrapolated size was fitted to (None: built and counted). ``heights``: the z of the fluid particles and of the near-wall ones, of the build that
    gave the counts (at ``heights_dx``), which the layered estimate splits."""

    dim: int
    precision: str
    particles: float
    fluid: float
    coarse_fluid: float
    wall_elements: float
    near_wall: float
    dt: float
    estimated_from: tuple[int, int] | None = None
    layers: Layers | None = field(default=None, repr=False, compare=False)
    heights: tuple[np.ndarray, np.ndarray] | None = field(default=None, repr=False, compare=False)
    heights_dx: float = 0.0

    def planned_bytes(self) -> int:
        return memory.planned_bytes(int(round(self.particles)), int(round(self.wall_elements)))

    def step_seconds(self, threads: int) -> float:
        return step_seconds_of(self.dim, self.precision, self.fluid - self.coarse_fluid, self.coarse_fluid,
                               self.near_wall, self.particles, threads)


def resolution_key(cfg: Config) -> str:
    """The case's one ``*_over_dx`` geometry key."""
    keys = [f.name for f in fields(cfg.geometry) if f.name.endswith("_over_dx")]
    if len(keys) != 1:
        raise ValueError(f"case {cfg.case!r} has {len(keys)} resolution keys (*_over_dx), expected one")
    return keys[0]


def counted(cfg: Config) -> Size:
    """Build ``cfg`` unpacked and count it."""
    from shipsph.cases.registry import build

    m = build(apply_overrides(cfg, ["startup.pack_iterations=0"])).model
    fluid = m.store.kinds == FLUID
    near = near_wall_mask(m)
    z = m.store.positions[2]
    dt = time_step(m.kernel.h_ref, m.scheme.c0, cfg.numerics.cfl, m.scheme.alpha, m.scheme.dim, None)
    return Size(m.scheme.dim, m.options.precision, m.store.n, int(np.count_nonzero(fluid)),
                int(np.count_nonzero(fluid & coarse_particles(m))), m.walls.n, int(np.count_nonzero(near)), dt,
                layers=m.layers, heights=(z[fluid], z[near]), heights_dx=m.options.dx)


def size(cfg: Config, uniform: Size | None = None, quick: bool = False) -> Size:
    """The case's counts at its resolution: exact up to EXACT_PARTICLES, estimated above.
    For a layered ``cfg``: ``uniform``, the same case's uniform size when it is known already
    (built -> this one is built too; estimated -> this one is split from it when it is large);
    ``quick``: split from that estimate without building even a small layered lattice at n (the
    lattice ``shipsph check`` shows beside the uniform one: 4 % at the towing case's default)."""
    key = resolution_key(cfg)
    n = getattr(cfg.geometry, key)
    if uniform is not None and uniform.estimated_from is None:
        return counted(cfg)
    probe_n, probe = _probe(cfg, key, n)
    if probe_n == n:
        return probe
    if quick and uniform is not None:
        return _split(uniform, probe.layers, n / probe_n)
    if probe.particles * (n / probe_n) ** probe.dim <= EXACT_PARTICLES:
        return counted(cfg)
    if not getattr(cfg.geometry, "layered", False):
        return _extrapolated(cfg, key, n, probe_n, probe)
    uniform = uniform or size(apply_overrides(cfg, ["geometry.layered=false"]))
    return counted(cfg) if uniform.estimated_from is None else _split(uniform, probe.layers, n / probe_n)


def _probe(cfg: Config, key: str, n: int) -> tuple[int, Size]:
    """The case counted at the lowest resolution that builds (a layer or a buffer may need more
    than the key's minimum)."""
    meta = next(f for f in fields(cfg.geometry) if f.name == key).metadata
    probe_n = max(2, int(meta.get("ge") or 2))
    while True:
        try:
            return probe_n, counted(_at(cfg, key, probe_n))
        except ConfigError:
            if probe_n >= n:
                raise
            probe_n = min(n, probe_n + max(1, probe_n // 4))


def _at(cfg: Config, key: str, n: int) -> Config:
    return replace(cfg, geometry=replace(cfg.geometry, **{key: n}))


def _fit(n_a: int, q_a: float, n_b: int, q_b: float, power: int, n: float) -> float:
    """q(n) = a n^p + b n^(p-1) through (n_a, q_a) and (n_b, q_b), at n; the pure power law
    through the larger build where the fit would go negative."""
    y_a, y_b = q_a / n_a ** (power - 1), q_b / n_b ** (power - 1)  # q / n^(p-1) = a n + b
    a = (y_b - y_a) / (n_b - n_a)
    q = (a * (n - n_a) + y_a) * n ** (power - 1)
    return q if q > 0.0 else q_b * (n / n_b) ** power


def _extrapolated(cfg: Config, key: str, n: int, probe_n: int, probe: Size) -> Size:
    """A uniform lattice at n from two builds: n_b of about FIT_PARTICLES and n_a below it."""
    d = probe.dim
    n_b = max(probe_n + 1, int((FIT_PARTICLES * probe_n**d / probe.particles) ** (1.0 / d)))
    # the lower build at n_b/2, or the probe's when it is not much coarser (one build fewer)
    n_a = probe_n if probe_n >= n_b / 3 else max(probe_n, int(round(n_b / 2)))
    a = probe if n_a == probe_n else counted(_at(cfg, key, n_a))
    b = counted(_at(cfg, key, n_b))
    fit = lambda name, p: _fit(n_a, getattr(a, name), n_b, getattr(b, name), p, n)  # noqa: E731
    return Size(d, b.precision, fit("particles", d), fit("fluid", d), 0.0, fit("wall_elements", d - 1),
                fit("near_wall", d - 1), b.dt * n_b / n, estimated_from=(n_a, n_b),
                heights=b.heights, heights_dx=b.heights_dx)


def _above(z: np.ndarray, dz: float, level: float) -> float:
    """The fraction of the water the particles at heights z (each a layer dz thick) hold above
    ``level``: a continuous function of the level, unlike a count of the z."""
    if z.size == 0:
        return 0.0
    return float(np.clip((z + 0.5 * dz - level) / dz, 0.0, 1.0).mean())


def _split(uniform: Size, probe_layers: Layers | None, scale: float) -> Size:
    """The layered lattice at n from the uniform one at n: the fine lattice above the interface
    the case places at n, the coarse one below it with (dx_c/dx)^d fewer particles."""
    if probe_layers is None or probe_layers.placement is None or uniform.heights is None:
        raise ValueError("a layered size needs the layers' placement and the uniform lattice's heights")
    ratio = probe_layers.ratio
    try:
        layers = Layers.below_surface(probe_layers.dx / scale, *probe_layers.placement, ratio)
    except ValueError as exc:
        raise ConfigError(f"geometry.interface_depth: {exc}") from None
    thin = (layers.dx / layers.dx_coarse) ** uniform.dim
    z_fluid, z_near = uniform.heights
    f = _above(z_fluid, uniform.heights_dx, layers.z_interface)
    f_near = _above(z_near, uniform.heights_dx, layers.z_interface)
    keep = f + (1.0 - f) * thin
    return replace(uniform, particles=uniform.particles * keep, fluid=uniform.fluid * keep,
                   coarse_fluid=uniform.fluid * (1.0 - f) * thin,
                   near_wall=uniform.near_wall * (f_near + (1.0 - f_near) * thin), layers=layers)


def describe(cfg: Config, s: Size, threads: int) -> dict:
    """What ``shipsph check`` prints for one lattice."""
    steps = math.ceil(cfg.run.t_end / s.dt)
    step_s = s.step_seconds(threads)
    out = {"particles": int(round(s.particles))}
    if s.coarse_fluid:
        out["coarse_particles"] = int(round(s.coarse_fluid))
    out.update({"wall_elements": int(round(s.wall_elements)), "memory_MB": round(s.planned_bytes() / 2**20, 2),
                "dt_s": s.dt, "steps": steps, "step_s": float(f"{step_s:.4g}"),
                "estimated_run_time_s": round(steps * step_s, 1)})
    if s.estimated_from is not None:
        n_a, n_b = s.estimated_from
        split = " (the uniform lattice's, split at the interface)" if s.layers is not None else ""
        out["counts"] = (f"estimated{split} from builds at geometry.{resolution_key(cfg)} = {n_a} and {n_b}: "
                         "particles within about 4 %, wall elements 10 %, step time 5 % (cases/size.py)")
    return out
