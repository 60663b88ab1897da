"""The delta-SPH scheme (Antuono et al. 2010; METHOD.md section 1).

The equations, written once: pair terms (``physics.pairs``), per-particle totals
(``physics.totals``), the equation of state, forcing, the time step. No loop over particles
or pairs lives here (the loops are ``shipsph.gather``'s; the architecture test checks it), and
no numba import: device functions are compiled through ``shipsph.backend``.
"""

from shipsph.physics.forcing import DampingZone, PressurePatch, RelaxationZone
from shipsph.physics.ramps import ramp, ramp_acceleration, ramp_rate
from shipsph.physics.eos import pressure_from_density, hydrostatic_density
from shipsph.physics.params import SchemeParams, pack_params
from shipsph.physics.rates import finish_rates
from shipsph.physics.timestep import time_step

__all__ = [
    "SchemeParams",
    "pack_params",
    "pressure_from_density",
    "hydrostatic_density",
    "finish_rates",
    "time_step",
    "PressurePatch",
    "RelaxationZone",
    "DampingZone",
    "ramp",
    "ramp_rate",
    "ramp_acceleration",
]
