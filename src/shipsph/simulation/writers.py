"""What a run writes: the diagnostics rows and particle snapshots on the output schedule,
and checkpoints. Every file is written whole or not at all (a temporary name, then a rename);
only rank 0 writes, from the global view (``simulation.view``)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from shipsph.config import ConfigError
from shipsph.diagnostics import summary, vorticity
from shipsph.io import (
    CsvWriter,
    PvdIndex,
    SeriesIndex,
    checkpoint_name,
    list_checkpoints,
    write_checkpoint,
    write_text_atomic,
    write_vtkhdf,
    write_vtu,
)
from shipsph.particles import FLUID
from shipsph.simulation.restart import model_arrays

BASE_COLUMNS = ("time", "dt", "n_particles", "mass", "e_kin", "e_pot", "e_elastic", "max_u",
                "rho_min", "rho_max", "clamp_events", "inside_walls")


def diagnostics_row(m, probes: dict) -> dict:
    """The global sums of the fluid (buffer particles are not part of the water's budget),
    the counters and the case's probes, for the model ``m`` as it is now."""
    fluid = m.store.kinds == FLUID
    s = summary(m.store, m.scheme.rho0, m.scheme.c0, m.gravity(m.time), select=fluid)
    row = {"time": m.time, "dt": m.last_dt if m.step_count else 0.0, "n_particles": int(fluid.sum())}
    row.update(s)
    row["clamp_events"] = m.stats.clamp_events
    row["inside_walls"] = m.inside_walls()
    for name, f in probes.items():
        row[name] = f(m)
    return row


def write_snapshot(m, path: Path, mask: np.ndarray | None = None) -> None:
    """The particles of ``m`` (or those in ``mask``) with their derived fields, as VTU or VTKHDF
    by the file's suffix. Refreshes ``m``'s derived fields (and sorts its particles)."""
    m.refresh_derived()
    omega = vorticity(m)  # the same (cell, id) order as the refreshed fields
    st, n = m.store, m.store.n
    sel = slice(None) if mask is None else mask
    fields = {
        "velocity": st.velocities.T[sel],
        "pressure": m.p[:n][sel],
        "density": st["rho"][sel],
        "volume": m.vol[:n][sel],
        "mass": st["m"][sel],
        "gamma": m.gamma[:n][sel],
        "lambda_min": m.lmin[:n][sel],
        "vorticity": omega.T[sel],
        "kind": st.kinds.astype(np.int32)[sel],
        "global_id": st.ids[sel],
    }
    if m.openings is not None:  # Lagrangian trackers: the inflow layer each particle came through
        fields["inflow_layer"] = m.openings.inflow_layer(st.ids)[sel]
    writer = write_vtu if path.suffix == ".vtu" else write_vtkhdf
    writer(path, st.positions.T[sel], fields, time=m.time)


def checkpoint_attrs(config, n_out: int) -> dict:
    """What a checkpoint holds beside the model's state: the output count and the case."""
    from shipsph.backend import get_threads

    return {"n_out": n_out, "case": config.case, "config_toml": config.to_toml(),
            "problem_digest": config.problem_digest(), "threads": int(get_threads())}


def save_checkpoint(path: Path, m, config, n_out: int) -> Path:
    arrays, attrs = model_arrays(m)
    attrs.update(checkpoint_attrs(config, n_out))
    path.parent.mkdir(parents=True, exist_ok=True)
    write_checkpoint(path, arrays, attrs)
    return path


class Outputs:
    """The files of the output schedule in OUT (rank 0 only; nothing without an OUT): the case
    file and its digest, the theory reference, ``diagnostics.csv`` and the snapshot series."""

    def __init__(self, name: str, config, probes: dict, reference: dict, out: Path | None,
                 resumed: bool, n_out: int):
        self.name, self.config, self.probes, self.out = name, config, probes, out
        rc = config.run
        self.ext = ".vtu" if rc.output_format == "vtu" else ".vtkhdf"
        self.snapshot_every = rc.snapshot_every
        self.series = self.csv = None
        if out is None:
            return
        out.mkdir(parents=True, exist_ok=True)
        (out / "particles").mkdir(exist_ok=True)
        write_text_atomic(out / "case.toml", config.to_toml())
        write_text_atomic(out / "case.sha256", config.digest() + "\n")
        if reference:
            write_text_atomic(out / "reference.json", json.dumps(reference, indent=1))
        index = PvdIndex if self.ext == ".vtu" else SeriesIndex
        self.series = index(out / ("particles.pvd" if self.ext == ".vtu" else "particles.vtkhdf.series"))
        columns = list(BASE_COLUMNS) + list(probes)
        try:
            self.csv = CsvWriter(out / "diagnostics.csv", columns, keep_rows=n_out if resumed else None)
        except ValueError as exc:
            raise ConfigError(f"cannot resume: {exc}") from None

    def resume_series(self, time: float) -> None:
        """Continue the snapshot index of a resumed run: the entries up to its last counted output
        (the last row kept of the CSV; an uncounted last state of a run stopped by max_steps is
        dropped with its row), at ``time`` at the latest."""
        if self.series is not None:
            self.series.load()
            last = self.csv.last_kept if self.csv is not None else None
            self.series.keep_until(min(time, float(last["time"])) if last else time)

    def write(self, v, n_out: int, final: bool) -> dict:
        """Output number ``n_out`` of the view ``v``: its row (returned), in the CSV and, on the
        snapshot schedule (the first output, every snapshot_every-th, the final), a snapshot."""
        row = diagnostics_row(v, self.probes)
        if self.csv is not None:
            self.csv.write(row)
        every = self.snapshot_every
        if self.series is not None and (n_out == 0 or final or (every and n_out % every == 0)):
            name = f"particles/{self.name}_{n_out:05d}{self.ext}"
            write_snapshot(v, self.out / name)
            self.series.add(name, v.time)
        return row

    def close(self) -> None:
        if self.csv is not None:
            self.csv.close()


class Checkpoints:
    """``OUT/checkpoints``: one file per checkpoint, named by step; the newest
    ``run.checkpoints_kept`` are kept."""

    def __init__(self, config, folder: Path | None):
        self.config, self.folder = config, folder
        self.last: Path | None = None

    def write(self, v, n_out: int) -> Path:
        path = save_checkpoint(self.folder / checkpoint_name(v.step_count), v, self.config, n_out)
        for old in list_checkpoints(self.folder)[: -self.config.run.checkpoints_kept]:
            old.unlink(missing_ok=True)
        self.last = path
        return path
