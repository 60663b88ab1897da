"""Layer mixing on a multi-resolution lattice (METHOD 6): particles keep the mass of the
layer they started in, so a coarse particle carried above the interface, or a fine one
carried well below it, is resolution in the wrong place. Counted per output; the run warns
when the count grows (thicken the fine layer: geometry.interface_depth)."""

from __future__ import annotations

import sys

import numpy as np

from shipsph.geometry.lattice import is_coarse
from shipsph.particles import FLUID


def layer_mixing(store, layers, dim: int, rho0: float, radius: float) -> tuple[int, int]:
    """(coarse fluid particles above the interface, fine ones more than ``radius`` [m] below it)."""
    fluid = store.kinds == FLUID
    coarse = is_coarse(store["m"] / rho0, layers.dx, dim)
    z = store["z"]
    above = int(np.count_nonzero(fluid & coarse & (z > layers.z_interface)))
    below = int(np.count_nonzero(fluid & ~coarse & (z < layers.z_interface - radius)))
    return above, below


def mixing_probes(layers, dim: int, rho0: float, radius: float, warn_at: int = 10) -> dict:
    """Diagnostics columns ``coarse_above``, ``fine_below``; a warning on stderr each time
    their sum first exceeds ``warn_at`` and each time it doubles after that."""
    state = {"key": None, "counts": (0, 0), "warned": warn_at // 2}

    def counts(m):
        key = (m.step_count, m.time)
        if state["key"] != key:
            state["key"], state["counts"] = key, layer_mixing(m.store, layers, dim, rho0, radius)
            total = sum(state["counts"])
            if total > max(warn_at, 2 * state["warned"]):
                state["warned"] = total
                above, below = state["counts"]
                print(f"shipsph: warning: at t = {m.time:.4g} s the layers mix: {above} coarse particles above the "
                      f"interface z = {layers.z_interface:g} m, {below} fine ones more than R below it; a thicker "
                      "fine layer (geometry.interface_depth) keeps the resolution where the flow is", file=sys.stderr)
        return state["counts"]

    return {"coarse_above": lambda m: counts(m)[0], "fine_below": lambda m: counts(m)[1]}
