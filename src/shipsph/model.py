"""Composition root: particles + delta-SPH scheme + walls + neighbour search.

One time step (ARCHITECTURE.md section 5):

    prepare    sort particles by (cell, id) on the global grid, build the cell list
    k1         rates at t_n  ->  dt from the state at t_n (METHOD.md 1.7)
    RK4        stages 2-4 reuse the cell list (valid while displacements < skin R / 2;
               a stage that moves further is rejected and the step retried with dt/2)
    end_step   wall clamp (R2), start-up velocity damping

``rates`` evaluates one stage: EOS, pass 1 (B, L, grad rho), pass 2 (fluid terms),
wall terms (boundary integrals, gamma), and the final combination.

Only FLUID particles are integrated with the SPH equations (the *targets*); halos, mirror
ghosts and inflow/outflow buffer particles are neighbours whose rates come from their
owner, their source or the buffer rule (``boundaries.openings``).
"""

from __future__ import annotations

import copy
import math
import time
from collections import defaultdict
from dataclasses import dataclass

import numpy as np

from shipsph.boundaries import (
    MirrorPlane,
    body_forces,
    wall_pressure,
    wall_pressure_forces,
    WallElements,
    WallOptions,
    MovingWalls,
    add_wall_terms,
    clamp_to_walls,
    count_inside_walls,
)
from shipsph.boundaries.normal_flux import GammaTable
from shipsph.integrate import RK4
from shipsph.neighbours import CellGrid, build_cell_list
from shipsph.parallel import LoadBalancer, SerialComm, initial_slabs
from shipsph.parallel.halo import DistributedParticles
from shipsph.particles import FLUID, INFLOW, OUTFLOW, ParticleStore, owned
from shipsph.gather import N_ROWS, compute_fluid_rates, compute_gradients, pack_gradient, pack_mixed
from shipsph.physics import (
    SchemeParams,
    finish_rates,
    pack_params,
    pressure_from_density,
    ramp,
    time_step,
)


@dataclass(frozen=True)
class ModelOptions:
    """Numerical options outside the scheme proper.

    dx: particle spacing [m]; cfl: acoustic Courant number on h (METHOD 1.7, 1.5);
    skin: neighbour-list skin as a fraction of R; clamp: R2 on/off; clamp_distance:
    d_min as a fraction of dx (0.25); ramp_time: gravity ramp duration [s] (0 = off);
    damping_time [s] and damping_rate zeta [1/s]: start-up velocity damping (0 = off).
    """

    dx: float
    cfl: float = 1.5
    skin: float = 0.2
    clamp: bool = True
    clamp_distance: float = 0.25
    ramp_time: float = 0.0
    damping_time: float = 0.0
    damping_rate: float = 0.0
    max_retries: int = 6
    symmetry_plane: bool = False  # mirror ghosts about y = 0 (half domain, METHOD 2.7)
    block_pairs: bool = False  # drop the pairs through the hull's centre-plane profile from the sums (R3)
    precision: str = "double"  # "mixed": the fluid passes' pair geometry in float32 (gather.mixed)


@dataclass
class StepStats:
    clamp_events: int = 0
    skin_retries: int = 0
    steps: int = 0


class Model:
    """Built complete by its constructor: ``openings`` (a channel's inflow/outflow buffers,
    ``boundaries.OpenBoundaries``), ``forcing`` (external body-force fields, each with
    ``.accelerations(t, pos (3, k), vel (3, k)) -> (3, k)``) and ``profile`` (a half hull's
    centre-plane profile, ``geometry.CentrePlaneProfile``: the clamp and the penetration count
    ignore the wall elements behind it; with ``options.block_pairs`` the sums drop the pairs
    through it) and ``motions`` (moving or deforming walls, ``boundaries.motion``: ``walls`` are
    then the fixed ones, and the model's ``walls`` are all of them at its time, regenerated for
    every RK stage) are arguments, nothing is attached afterwards. The run's state beside the
    particles (time, step, counters) goes in and out through ``state_dict``/``load_state``."""

    # per-rank counters of ``state_dict``: the run's total is their sum over the ranks
    SUMMED = ("clamp_events",)

    def __init__(self, store: ParticleStore, scheme: SchemeParams, walls: WallElements | None,
                 wall_options: WallOptions, grid: CellGrid, options: ModelOptions, *, openings=None,
                 forcing=(), profile=None, layers=None, motions=()):
        self.store = store
        self.scheme = scheme
        self.kernel = scheme.kernel
        self.walls = walls if walls is not None else WallElements.empty(scheme.dim)
        self.wall_options = wall_options
        # interpolations *onto* walls (wall pressure, wetness, the free-surface scan) take only
        # particles at most dx/2 behind an element's plane: no element gets wet through a hull
        self.shepard_visibility = 0.5 * options.dx
        self.grid = grid
        self.options = options
        if not self.walls.sorted_into(grid):  # the case sorted them for packing; a replica shares them
            self.walls.sort_into(grid)
        self.moving = MovingWalls(self.walls, motions, grid) if motions else None
        self._walls_time = None
        self.gamma_table = GammaTable(self.kernel)
        self.integrator = RK4()
        self.time = 0.0
        self.step_count = 0
        self.stats = StepStats()
        self.cells = None
        self.mirror = MirrorPlane(0.0) if options.symmetry_plane else None
        self.targets = np.zeros(0, dtype=np.int64)
        self.ghosts = self.ghost_src = np.zeros(0, dtype=np.int64)
        self.openings = openings
        self.inflow = self.outflow = np.zeros(0, dtype=np.int64)
        self.forcing = tuple(forcing)
        self.profile = profile
        # the layered lattice the case was built on (geometry.lattice.Layers; None: uniform): only
        # a description, the scheme never reads it (the layer is in the masses, METHOD 6)
        self.layers = layers
        self._skin_limit2 = (0.5 * options.skin * self.kernel.radius) ** 2
        # the largest displacement of any particle (all ranks) since the cell list was built:
        # the passes prune their strips at R + moved instead of the skin bound
        self.moved = 0.0
        self.comm = SerialComm()
        self.domain: DistributedParticles | None = None
        self.balancer = LoadBalancer()
        self.timing: dict[str, float] = defaultdict(float)  # wall seconds by phase (benchmarks)
        self._alloc(store.data.shape[1])
        self.last_dt = math.nan
        self.drop_ghosts()  # index the targets and the buffers
        self.move_walls(self.time)

    # -- the run's state beside the particles ---------------------------------------------
    def state_dict(self) -> dict:
        """Time, step count and every counter, the openings' totals included (plain numbers):
        what a checkpoint holds beside the particles, what the failure dump falls back to and
        what the MPI replica is given. The walls are not in it: they follow from the case."""
        s = self.stats
        state = {"time": self.time, "step": self.step_count, "last_dt": self.last_dt,
                 "next_gid": self.store.next_gid, "clamp_events": s.clamp_events,
                 "skin_retries": s.skin_retries, "steps": s.steps}
        if self.openings is not None:
            state.update(self.openings.state_dict())
        return state

    def load_state(self, state: dict) -> None:
        self.time, self.step_count = float(state["time"]), int(state["step"])
        self.last_dt = float(state["last_dt"])
        self.store.next_gid = int(state["next_gid"])
        self.stats = StepStats(int(state["clamp_events"]), int(state["skin_retries"]), int(state["steps"]))
        if self.openings is not None:
            self.openings.load_state(state)
        self.move_walls(self.time)

    @property
    def fixed_walls(self) -> WallElements:
        """The wall elements that do not move (all of them without motions): a checkpoint's."""
        return self.walls if self.moving is None else self.moving.fixed

    def move_walls(self, t: float, force: bool = False) -> None:
        """Make ``walls`` those at time t (moving walls only; the wall state follows from t);
        ``force``: also when they were made for t already (the fixed ones changed)."""
        if self.moving is None or (t == self._walls_time and not force):
            return
        self.walls = self.moving.at(t)
        self._walls_time = t

    def summed_keys(self) -> tuple[str, ...]:
        """The keys of ``state_dict`` that are per-rank counters (the total is their sum)."""
        return self.SUMMED + (() if self.openings is None else self.openings.summed_keys())

    def global_state(self) -> dict:
        """``state_dict`` of the whole run (collective under MPI): the per-rank counters summed
        over the ranks, ``next_gid`` the largest."""
        state = self.state_dict()
        if self.comm.size > 1:
            for key in self.summed_keys():
                state[key] = self.comm.allreduce(state[key], "sum")
            state["next_gid"] = self.comm.allreduce(state["next_gid"], "max")
        return state

    def replica(self, store: ParticleStore) -> "Model":
        """A serial model of the same case holding ``store``: what outputs measure and write
        (every rank's particles gathered, or a copy), so that measuring never changes the model
        that runs. Give it the run's state with ``load_state(global_state())``."""
        openings = None if self.openings is None else copy.copy(self.openings)
        motions = () if self.moving is None else self.moving.motions
        return Model(store, self.scheme, self.fixed_walls, self.wall_options, self.grid, self.options,
                     openings=openings, forcing=self.forcing, profile=self.profile, layers=self.layers,
                     motions=motions)

    # -- distribution over MPI ranks ---------------------------------------------------
    def distribute(self, comm, balancer: LoadBalancer | None = None) -> None:
        """Keep this rank's slab of a model every rank built whole (METHOD 8.1). Slabs start
        balanced by particle count; ``balancer`` (parallel.LoadBalancer) moves them later."""
        self.comm = comm
        self.balancer = balancer or LoadBalancer()
        if comm.size == 1:
            self.domain = None
            return
        ix = self.grid.cell_coords(self.store.positions)[0]
        slabs = initial_slabs(comm, ix, self.grid.shape[0], self.grid.reach)
        self.store.keep(slabs.owner(ix) == comm.rank)
        self.domain = DistributedParticles(comm, slabs)

    def balance(self) -> None:
        """One call of the load balancer (collective); particles move at the next migration."""
        t0 = time.perf_counter()
        compute = self.timing["rates"] - self.timing["halo_refresh"]
        d = self.domain
        d.slabs = self.balancer.balance(self.comm, d.slabs, self.grid.cell_coords(self.store.positions)[0], compute)
        self.timing["balance"] += time.perf_counter() - t0

    def gather(self, root: int = 0):
        """(data, gid, kind) of all owned particles, sorted by global id, on ``root``."""
        st = self.store
        own = np.flatnonzero(owned(st.kinds)) if self.domain is not None else np.arange(st.n)
        parts = self.comm.gather(st.columns(own), root=root)
        if parts is None:
            return None
        data = np.concatenate([p[0] for p in parts], axis=1)
        gid = np.concatenate([p[1] for p in parts])
        kind = np.concatenate([p[2] for p in parts])
        order = np.argsort(gid, kind="stable")
        return data[:, order], gid[order], kind[order]

    # -- work arrays -------------------------------------------------------------------
    def _alloc(self, cap: int) -> None:
        self._cap = cap
        self.vol = np.zeros(cap)
        self.p = np.zeros(cap)
        self.grad = np.zeros((3, cap))
        self.lmin = np.zeros(cap)
        self.drho = np.zeros(cap)
        self.gradp = np.zeros((3, cap))
        self.visc = np.zeros((3, cap))
        self.gamma = np.ones(cap)
        self.d32 = np.zeros((N_ROWS, cap if self.options.precision == "mixed" else 0), dtype=np.float32)

    @property
    def state(self) -> np.ndarray:
        return self.store.state

    # -- physics of one stage ----------------------------------------------------------
    def gravity(self, t: float) -> np.ndarray:
        return np.asarray(self.scheme.gravity, dtype=float) * ramp(t, self.options.ramp_time)

    def body_acceleration(self, t: float) -> np.ndarray:
        """Gravity (with its ramp) plus the frame acceleration of a ramped stream [m/s^2]."""
        g = self.gravity(t)
        return g if self.openings is None else g + self.openings.frame_acceleration(t)

    def rates(self, t: float, state: np.ndarray, out: np.ndarray) -> None:
        """d(state)/dt into ``out``. ``state`` is the store's own block (RK4 updates it in
        place). The compiled passes get the full-capacity arrays (store.data, grad, gradp,
        visc) and the target indices: a view [:, :n] is C-contiguous only when n equals the
        capacity, and numba compiles another specialisation for each memory layout, whose
        vectorised sums round differently; fixed layouts keep the result independent of
        capacity, and hence of the number of MPI ranks."""
        t_rates = time.perf_counter()
        self.move_walls(t)
        st = self.store
        n = st.n
        if state.base is not st.data and state is not st.data:
            raise ValueError("Model.rates evaluates the store's own state (the integrator updates it in place)")
        sp = self.scheme
        data = st.data
        rho = data[6, :n]
        vol, p = self.vol[:n], self.p[:n]
        np.divide(data[7, :n], rho, out=vol)
        pressure_from_density(rho, sp.c0, sp.rho0, out=p)
        g = self.body_acceleration(t)
        prm = pack_params(sp, gravity=g)
        lmin = self.lmin[:n]
        tg, gh, src = self.targets, self.ghosts, self.ghost_src
        ob = self.openings
        pr = self.profile if self.options.block_pairs else None
        mixed = self.d32 if self.d32.shape[1] else None
        if mixed is not None:
            pack_mixed(data, vol, p, self.cells, prm, mixed, n)
        clock = time.perf_counter()
        compute_gradients(data, vol, self.cells, prm, self.grad, lmin, targets=tg, profile=pr, moved=self.moved,
                          mixed=mixed)
        clock = self._lap("pass1", clock)
        if ob is not None:
            ob.set_gradient(self.grad, self.inflow, g[2])
            ob.set_gradient(self.grad, self.outflow, g[2])
        if self.domain is not None:  # the halos' density gradient from their owners
            t0 = time.perf_counter()
            self.domain.refresh(self.grad[:, :n])
            self.timing["halo_refresh"] += time.perf_counter() - t0
        if gh.size:  # the images' density gradient for pass 2
            MirrorPlane.mirror_columns(self.grad, gh, src, flip_rows=(1,))
        if mixed is not None:
            pack_gradient(self.grad, mixed, n)
        drho, gamma = self.drho[:n], self.gamma[:n]
        compute_fluid_rates(data, vol, p, self.grad, self.cells, prm, drho, self.gradp, self.visc, targets=tg,
                            profile=pr, moved=self.moved, mixed=mixed)
        clock = self._lap("pass2", clock)
        add_wall_terms(data, p, self.cells, prm, self.walls, self.gamma_table, self.wall_options,
                       drho, self.gradp, gamma, targets=tg, profile=pr)
        clock = self._lap("walls", clock)
        if gh.size:
            gamma[gh] = 1.0
        finish_rates(data[:7, :n], self.gradp[:, :n], self.visc[:, :n], drho, gamma, g, out)
        for field in self.forcing:
            out[3:6, tg] += field.accelerations(t, data[0:3, tg], data[3:6, tg])
        if ob is not None:
            ob.set_rates(t, data, self.inflow, self.outflow, out)
        if self.domain is not None:  # the halos advance with their owners' rates
            t0 = time.perf_counter()
            self.domain.refresh(out)
            self.timing["halo_refresh"] += time.perf_counter() - t0
        if gh.size:  # d(y)/dt = v and dv/dt flip sign: RK4 keeps each ghost its source's image
            MirrorPlane.mirror_columns(out, gh, src, flip_rows=(1, 4))
        self.timing["rates"] += time.perf_counter() - t_rates

    def _lap(self, phase: str, since: float) -> float:
        """Add the wall time since ``since`` to ``timing[phase]``; returns now."""
        now = time.perf_counter()
        self.timing[phase] += now - since
        return now

    def accept_stage(self, state: np.ndarray, start: np.ndarray) -> bool:
        """True while no particle moved further than the skin allows since the cell list was
        built; records that largest displacement (``moved``, the same on every rank)."""
        d = state[0:3] - start[0:3]
        d2 = float(np.max(np.einsum("kn,kn->n", d, d), initial=0.0))
        if self.domain is not None:
            d2 = float(self.comm.allreduce(d2, "max"))
        ok = d2 <= self._skin_limit2
        self.moved = math.sqrt(d2) if ok else 0.0
        return ok

    # -- one step ----------------------------------------------------------------------
    def prepare(self) -> None:
        """(Re)make the ghosts, sort by (cell, id) and build the cell list for the coming step."""
        st = self.store
        self.drop_ghosts()
        if self.domain is not None:
            t0 = time.perf_counter()
            self.domain.migrate(st, self.grid)
            t1 = time.perf_counter()
            self.domain.make_halos(st, self.grid)
            self.timing["migration"] += t1 - t0
            self.timing["halo_build"] += time.perf_counter() - t1
        if self.mirror is not None:
            self.mirror.add_ghosts(st, self.grid.search_radius)
        if st.data.shape[1] != self._cap:
            self._alloc(st.data.shape[1])
        t0 = time.perf_counter()
        perm, self.cells = build_cell_list(self.grid, st.positions, st.ids)
        self.moved = 0.0
        st.permute(perm)
        self._lap("cell_list", t0)
        if self.mirror is not None:
            self.ghosts, self.ghost_src = MirrorPlane.sources(st)
        kinds = st.kinds
        if self.mirror is not None or self.domain is not None or self.openings is not None:
            self.targets = np.flatnonzero(kinds == FLUID)
        else:
            self.targets = np.arange(st.n, dtype=np.int64)
        if self.openings is not None:
            self.inflow, self.outflow = np.flatnonzero(kinds == INFLOW), np.flatnonzero(kinds == OUTFLOW)
        if self.domain is not None:
            self.domain.build_maps(st, self.grid)

    def drop_ghosts(self, derived: bool = False) -> None:
        """Remove the ghosts and halos (end of a step); ``derived``: compact p, V, gamma,
        lambda_min too."""
        if self.targets.size + self.inflow.size + self.outflow.size == self.store.n:
            return
        keep = owned(self.store.kinds)
        if derived:
            n = self.store.n
            for a in (self.vol, self.p, self.gamma, self.lmin, self.drho):
                a[: keep.sum()] = a[:n][keep]
        self.store.keep(keep)
        self.ghosts = self.ghost_src = np.zeros(0, dtype=np.int64)
        kinds = self.store.kinds
        self.targets = np.flatnonzero(kinds == FLUID)
        if self.openings is not None:
            self.inflow, self.outflow = np.flatnonzero(kinds == INFLOW), np.flatnonzero(kinds == OUTFLOW)

    def step(self, dt_max: float = math.inf) -> float:
        """Advance one time step; returns the dt taken."""
        t_step = time.perf_counter()
        self.prepare()
        k1 = np.empty_like(self.state)
        self.rates(self.time, self.state, k1)
        o = self.options
        dt = min(dt_max, time_step(self.kernel.h_ref, self.scheme.c0, o.cfl, self.scheme.alpha,
                                   self.scheme.dim, k1[3:6]))
        if self.domain is not None:
            dt = self.comm.allreduce(dt, "min")
        for _ in range(o.max_retries + 1):
            if self.integrator.step(self, self.time, dt, k1=k1):
                break
            self.stats.skin_retries += 1
            dt *= 0.5
        else:
            raise FloatingPointError(
                f"particles moved more than the neighbour skin even with dt = {dt:.3e} s at t = {self.time:.4f} s"
            )
        self.time += dt
        self.step_count += 1
        self.stats.steps += 1
        self.last_dt = dt
        self.move_walls(self.time)  # the clamp and the outputs see the walls of the new time
        self.end_step(dt)
        self.timing["step"] += time.perf_counter() - t_step
        return dt

    def end_step(self, dt: float) -> None:
        self.drop_ghosts()
        if self.openings is not None:
            t0 = time.perf_counter()
            self.openings.exchange(self.store, self.time)
            self.timing["openings"] += time.perf_counter() - t0
        if self.domain is not None and self.balancer.due(self.step_count):
            self.balance()
        o = self.options
        if o.clamp and self.walls.n:
            cell = self.grid.cell_ids(self.store.positions)
            self.stats.clamp_events += clamp_to_walls(
                self.store.data, cell, self.grid, self.walls, o.clamp_distance * o.dx, 0.5 * o.dx, n=self.store.n,
                profile=self.profile)
        if self.mirror is not None:  # a particle that crossed the symmetry plane is reflected back
            y, v = self.store.data[1, : self.store.n], self.store.data[4, : self.store.n]
            behind = y < 0.0
            if behind.any():
                y[behind], v[behind] = -y[behind], -v[behind]
        if o.damping_rate > 0.0 and self.time < o.damping_time:
            self.store.velocities[...] *= max(0.0, 1.0 - o.damping_rate * dt)

    # -- derived fields for output and diagnostics ---------------------------------------
    def refresh_derived(self) -> None:
        """Recompute p, V, gamma, lambda_min for the current state (for output). The passes
        compute gamma and lambda_min for the targets only: the buffer particles get 1 and NaN
        (not whatever an earlier particle left in those slots)."""
        self.prepare()
        self.rates(self.time, self.state, np.empty_like(self.state))
        n = self.store.n
        others = np.ones(n, dtype=bool)
        others[self.targets] = False
        self.gamma[:n][others] = 1.0
        self.lmin[:n][others] = np.nan
        self.drop_ghosts(derived=True)

    def body_forces(self, method: str = "pressure") -> np.ndarray:
        """(n_bodies, 3) force [N] of the fluid on each wall body (0: the tank) now, with a
        symmetry plane on the simulated half. method: "pressure" (Shepard wall pressure,
        sum pbar_k n_k S_k) or "exchange" (boundary-integral momentum exchange), METHOD 2.6."""
        return self.body_force_set((method,))[method]

    def body_force_set(self, methods=("pressure", "exchange")) -> dict[str, np.ndarray]:
        """``body_forces`` by each of ``methods``, from one evaluation of the rates. The two
        differ: the exchange is the force the dynamics applies to the water (its power closes
        the energy budget), the Shepard pressure the wall pressure the particles interpolate
        (validation/README.md, issue 17, session 22)."""
        unknown = set(methods) - {"pressure", "exchange"}
        if unknown:
            raise ValueError(f"body forces: unknown method(s) {sorted(unknown)}; expected 'pressure' or 'exchange'")
        self.prepare()
        self.rates(self.time, self.state, np.empty_like(self.state))
        n = self.store.n
        prm = pack_params(self.scheme, gravity=self.body_acceleration(self.time))
        forces = {}
        if "pressure" in methods:
            vis = self.shepard_visibility
            # the images stand in for the water beyond the plane: all particles interpolate
            y = self.walls.pos[1]
            weight = None if self.mirror is None else (y > 0.0) + 0.5 * (y == 0.0)  # the simulated half only
            forces["pressure"] = wall_pressure_forces(wall_pressure(self.store.data, self.p[:n], self.vol[:n],
                                                                    self.cells, prm, self.walls, vis),
                                                      self.walls, weight)
        if "exchange" in methods:  # the momentum exchange of the dynamics' own wall terms
            forces["exchange"] = body_forces(self.store.data, self.p[:n], self.vol[:n], self.cells, prm, self.walls,
                                             self.wall_options.visibility, self.targets, self.wall_options.mirror_y0,
                                             self.wall_options.impedance_filter)
        self.drop_ghosts(derived=True)
        return forces

    def inside_walls(self) -> int:
        if self.walls.n == 0:
            return 0
        cell = self.grid.cell_ids(self.store.positions)
        return count_inside_walls(self.store.live, cell, self.grid, self.walls, self.kernel.radius,
                                  profile=self.profile)

    def outside_domain(self) -> int:
        return int(self.grid.outside(self.store.positions).sum())
