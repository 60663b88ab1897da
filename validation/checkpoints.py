"""What the checkpoint diagnostics share (hull_pressure_split, wall_impedance_force, power_budget):
the command line RUN [--checkpoint INDEX] [--set KEY=VALUE ...], and the walls' impedance term alone."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from shipsph.boundaries import add_wall_terms
from shipsph.physics.params import pack_params
from shipsph.postprocess import load_checkpoint


def parser(doc: str) -> argparse.ArgumentParser:
    """RUN and --checkpoint INDEX (into the sorted checkpoints; -1, the newest); add more before parsing."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--checkpoint", type=int, default=-1)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a key of the run's case.toml (numerics.wall_impedance=element for a towing "
                         "run written before the key existed)")
    return ap


def load(args):
    """(Simulation, checkpoint path) for the parsed RUN, --checkpoint and --set."""
    return load_checkpoint(args.run, args.checkpoint, args.set)


def impedance_grad_p(m, impedance_filter=None) -> np.ndarray:
    """(3, n) wall part of grad p with zero pressure and no gravity: seed eq. 10's impedance
    rho c0 (u_i - u_k).n_k alone, as the model's wall options give it (``impedance_filter``
    overrides theirs). The model must be prepared (cells built)."""
    n = m.store.n
    opts = m.wall_options
    if impedance_filter is not None:
        opts = dataclasses.replace(opts, impedance_filter=tuple(impedance_filter))
    drho, gp, gam = np.zeros(n), np.zeros((3, n)), np.zeros(n)
    add_wall_terms(m.store.data, np.zeros(n), m.cells, pack_params(m.scheme, gravity=np.zeros(3)), m.walls,
                   m.gamma_table, opts, drho, gp, gam, n=n, targets=m.targets, profile=getattr(m, "profile", None))
    return gp
