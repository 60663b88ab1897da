"""Structure-of-arrays particle storage (ARCHITECTURE.md section 4)."""

from shipsph.particles.store import (
    FIELDS,
    FLUID,
    GHOST,
    HALO,
    INFLOW,
    OUTFLOW,
    KIND_NAMES,
    N_PROGNOSTIC,
    ParticleStore,
    field_index,
    owned,
)

__all__ = ["ParticleStore", "FIELDS", "N_PROGNOSTIC", "FLUID", "GHOST", "HALO", "INFLOW", "OUTFLOW", "KIND_NAMES", "owned", "field_index"]
