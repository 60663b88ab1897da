"""Hull files as a user brings them (issue 17): which end is the bow, where the draft is measured
from, and a real CAD triangulation with gaps (the KCS) accepted with a warning and filled by the
generalised winding number."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from shipsph.config import ConfigError
from shipsph.geometry import (
    GeometryError,
    TriangleMesh,
    bow_direction,
    particulars,
    read_mesh,
    require_hull,
    wigley_hull,
    winding_number,
)

HULLS = Path(__file__).resolve().parents[2] / "shared" / "validation-data" / "hulls"
DTMB = HULLS / "dtmb5415_fullscale_navaltoolbox.stl"
KCS = HULLS / "KCS_model_scale1to37.89_mm_gmsh.stl"
needs_files = pytest.mark.skipif(not (DTMB.is_file() and KCS.is_file()), reason="../shared hull files not found")


@needs_files
def test_the_bow_is_the_finer_end():
    """DTMB 5415 puts x = 0 at the aft perpendicular (its sonar dome, the lowest point, is at
    x = 139 m of 142: the bow is at +x); the KCS has its bulb at -x (x = 0 at the forward
    perpendicular, the bulb's tip at -213 mm, the transom at +6 228 mm); turned, either says the
    other end; the Wigley is symmetric."""
    dtmb = read_mesh(DTMB)
    assert dtmb.vertices[np.argmin(dtmb.vertices[:, 2]), 0] > 130.0  # the dome: the bow is at +x
    assert bow_direction(dtmb)[0] == 1
    assert bow_direction(dtmb.rotated("z", 180.0))[0] == -1
    kcs = read_mesh(KCS)
    assert bow_direction(kcs)[0] == -1 and bow_direction(kcs.rotated("z", 180.0))[0] == 1
    sign, why = bow_direction(wigley_hull())
    assert sign == -1 and "symmetric" in why


def test_ends_that_tell_neither_ask_for_the_key():
    """A hull finer at +x right at its end but fuller there further in: no guess."""
    w = wigley_hull(nx=80, nz=12)
    v = w.vertices.copy()
    x = v[:, 0] / 0.5  # -1 ... 1 along the hull
    v[:, 1] *= np.interp(x, [0.0, 0.7, 0.8, 0.9, 0.96, 1.0], [1.0, 1.5, 1.5, 1.0, 0.5, 0.5])  # the +x end only
    with pytest.raises(GeometryError, match="geometry.bow"):
        bow_direction(TriangleMesh(v, w.faces), "odd")


@needs_files
def test_a_cad_mesh_with_seams_passes_with_its_gap_report_and_a_holed_one_is_refused():
    kcs = read_mesh(KCS)
    rep, gaps = require_hull(kcs, "KCS")
    assert gaps is not None and gaps.open_edges > 500 and gaps.ambiguous == 0 and gaps.max_deviation < 0.05
    assert "1080 open edge(s)" in gaps.note("KCS") and gaps.probes == 16**3
    w = wigley_hull(nx=40, nz=12)
    keep = np.ones(len(w.faces), dtype=bool)
    keep[::3] = False  # a third of the facets gone: a sieve, not a hull
    with pytest.raises(GeometryError, match="too large to tell inside"):
        require_hull(TriangleMesh(w.vertices, w.faces[keep]), "sieve")
    closed, none = require_hull(wigley_hull(), "wigley")
    assert none is None and closed.closed


@needs_files
def test_the_kcs_fills_around_its_gaps_and_leaves_out_its_submerged_volume():
    """hullstatic with the KCS file at its own size (mm -> m: geometry.length = its 6.440 m x
    extent): accepted with the warning, its bow already at -x; no fluid particle lies inside it
    (winding number), and the water it leaves out converges on its submerged volume as dx
    shrinks (measured: 6.6 % short at T/dx = 3, 2.9 % at 5, 1.6 % at 7: the lattice's O(dx)
    surface error, not the gaps)."""
    from shipsph.cases.registry import build
    from shipsph.particles import FLUID

    short = []
    for n in (3, 5):
        sim = build("hullstatic", [f"geometry.hull={KCS}", "geometry.length=6.4402", "geometry.draft=0.285",
                                   f"geometry.draft_over_dx={n}", "geometry.tank_length=1.2",
                                   "geometry.tank_half_width=0.12", "geometry.symmetry=false",
                                   "startup.pack_iterations=0", "numerics.threads=1"])
        notes = " ".join(sim.hull_notes)
        assert "open edge" in notes and "bow at -x" in notes and "turned" not in notes
        st = sim.model.store
        fluid = st.positions[:, st.kinds == FLUID].T
        assert np.sum(winding_number(fluid, sim.hull) > 0.5) == 0
        dx, H = 0.285 / n, 2.0 * 0.285
        volume = particulars(sim.hull, 0.285, baseline=H - 0.285).volume
        tank = float(st["x"].max() + st["x"].min()) * 2.0 * (float(np.abs(st["y"]).max()) + 0.5 * dx) * H
        short.append(1.0 - (tank - fluid.shape[0] * dx**3) / volume)
    assert 0.0 < short[1] < 0.04 and short[1] < 0.6 * short[0], short
