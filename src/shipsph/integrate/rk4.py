"""Classical fourth-order Runge-Kutta (METHOD.md 1.7).

    k1 = f(t, Y),  k2 = f(t + dt/2, Y + dt/2 k1),  k3 = f(t + dt/2, Y + dt/2 k2),
    k4 = f(t + dt, Y + dt k3),  Y <- Y + dt/6 (k1 + 2 k2 + 2 k3 + k4)

The integrator knows only the small ``RatesModel`` protocol: a ``state`` array that it
updates in place and ``rates(t, state, out)``. ``accept_stage`` lets the model veto a
stage (for example when particles moved further than the neighbour-list skin); the step
is then undone and ``step`` returns False so the caller can retry with a smaller dt.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np


class RatesModel(Protocol):
    @property
    def state(self) -> np.ndarray: ...

    def rates(self, t: float, state: np.ndarray, out: np.ndarray) -> None: ...

    def accept_stage(self, state: np.ndarray, start: np.ndarray) -> bool: ...


class RK4:
    """Classical RK4 with caller-supplied first-stage rates (so dt can depend on k1)."""

    def step(self, model: RatesModel, t: float, dt: float, k1: np.ndarray | None = None) -> bool:
        y = model.state
        y0 = y.copy()
        k = np.empty_like(y)
        if k1 is None:
            model.rates(t, y, k)
        else:
            k[...] = k1
        acc = k.copy()
        for c, weight in ((0.5, 2.0), (0.5, 2.0), (1.0, 1.0)):
            np.multiply(k, c * dt, out=y)
            y += y0
            if not model.accept_stage(y, y0):
                y[...] = y0
                return False
            model.rates(t + c * dt, y, k)
            acc += weight * k
        np.multiply(acc, dt / 6.0, out=y)
        y += y0
        if not model.accept_stage(y, y0):
            y[...] = y0
            return False
        return True
