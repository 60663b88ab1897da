"""Structure-of-arrays particle storage (ARCHITECTURE.md section 4)."""

from shipsph.particles.store import (
    FIELDS,
    FLUID,
    GHOST,
    HALO,
    KIND_NAMES,
    N_PROGNOSTIC,
    ParticleStore,
    field_index,
)

__all__ = ["ParticleStore", "FIELDS", "N_PROGNOSTIC", "FLUID", "GHOST", "HALO", "KIND_NAMES", "field_index"]
