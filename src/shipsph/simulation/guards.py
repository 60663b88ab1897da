"""The guard checked after every step: NaN or inf in the state, a density off by more than
``DENSITY_BAND``, particles outside the domain. It stops the run with a SimulationError that
says what happened and what to change, and leaves the offending particles and the last good
state in ``OUT/failure/``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shipsph.io import write_text_atomic, write_vtkhdf
from shipsph.simulation.errors import SimulationError
from shipsph.simulation.writers import save_checkpoint, write_snapshot

DENSITY_BAND = 0.25  # |rho/rho0 - 1| beyond this is a blow-up for a weakly compressible run


def bad_particles(m) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Masks of this rank's particles: NaN/inf state, density out of the band (and finite),
    outside the domain (and finite)."""
    st = m.store
    bad_nan = ~np.all(np.isfinite(st.state), axis=0)
    with np.errstate(invalid="ignore"):
        bad_rho = ~(np.abs(st["rho"] / m.scheme.rho0 - 1.0) <= DENSITY_BAND)
    bad_out = m.grid.outside(st.positions) & ~bad_nan
    return bad_nan, bad_rho & ~bad_nan, bad_out


def check(m, comm, numerics) -> None:
    """Raise SimulationError if any particle of any rank is bad (collective: the counts are
    reduced over the ranks, so that every rank stops at the same step)."""
    bad_nan, bad_rho, bad_out = bad_particles(m)
    counts = np.array([bad_nan.sum(), bad_rho.sum(), bad_out.sum()])
    if comm.size > 1:
        counts = comm.allreduce(counts, "sum")
    if not counts.any():
        return
    ids = m.store.ids[bad_nan | bad_rho | bad_out][:10].tolist()
    if comm.size > 1:
        ids = sorted(i for part in comm.allgather(ids) for i in part)[:10]
    what = []
    if counts[0]:
        what.append(f"{int(counts[0])} particle(s) with NaN/inf state")
    if counts[1]:
        what.append(f"{int(counts[1])} particle(s) with density off by more than {DENSITY_BAND:.0%}")
    if counts[2]:
        what.append(f"{int(counts[2])} particle(s) outside the domain")
    hint = ("Probable causes: a time step too large (lower numerics.cfl, now "
            f"{numerics.cfl}), too coarse a resolution, or a speed of sound too low for the "
            f"flow (raise numerics.c0_factor, now {numerics.c0_factor}); particles leaving "
            "the domain usually mean a leaking wall set-up.")
    raise SimulationError(f"run stopped at t = {m.time:.6g} s (step {m.step_count}): {'; '.join(what)} "
                          f"(global ids {ids}). {hint}")


def write_failure(folder: Path, m, comm, view, good, exc: SimulationError, config, n_out: int) -> None:
    """The offending particles now, and the last good state ``good`` (snapshot + checkpoint).
    Collective: every rank sends its offending particles, rank 0 writes."""
    bad_nan, bad_rho, bad_out = bad_particles(m)
    bad = bad_nan | bad_rho | bad_out
    st = m.store
    flags = np.stack([bad_nan, bad_rho, bad_out]).astype(np.int8)[:, bad]
    parts = comm.gather((st.positions[:, bad], st.velocities[:, bad], st["rho"][bad], st.ids[bad], flags))
    t_bad = m.time
    v = view(good)  # collective
    if parts is None:
        return
    folder.mkdir(parents=True, exist_ok=True)
    pos, vel, rho, ids, fl = (np.concatenate([p[k] for p in parts], axis=-1) for k in range(5))
    write_vtkhdf(folder / "offending_particles.vtkhdf", np.nan_to_num(pos.T),
                 {"velocity": vel.T, "density": rho, "global_id": ids, "nan": fl[0],
                  "density_out_of_band": fl[1], "outside_domain": fl[2]}, time=t_bad)
    write_snapshot(v, folder / "last_good_state.vtkhdf")
    save_checkpoint(folder / "last_good_state.h5", v, config, n_out)
    write_text_atomic(folder / "README.txt", f"{exc}\n\noffending_particles.vtkhdf: the particles that "
                      "tripped the guard, one step after\nlast_good_state.vtkhdf / last_good_state.h5: the "
                      f"state at t = {good.time:.6g} s (step {good.step}), a snapshot for ParaView and a "
                      "checkpoint\nfor `shipsph run ... --resume failure/last_good_state.h5`.\n")
