"""``shipsph theory``: reference results that need no run.

    shipsph theory michell --hull wigley --froude 0.25 0.3 0.35 [--depth D] [--json]
    shipsph theory michell --hull hull.stl --length 5.72 --draft 0.248 --froude 0.28
"""

from __future__ import annotations

import json
import math

from shipsph.config import ConfigError


def add_parser(sub) -> None:
    th = sub.add_parser("theory", help="reference results without a run (Michell's thin-ship wave resistance)")
    kinds = th.add_subparsers(dest="theory", required=True)
    mi = kinds.add_parser("michell", help="Michell's wave resistance coefficient C_w per Froude number")
    mi.add_argument("--hull", default="wigley",
                    help="'wigley' (y = (B/2)(1 - (2x/L)^2)(1 - (z/T)^2)) or a closed STL/OBJ hull (x along the ship, z up)")
    mi.add_argument("--froude", type=float, nargs="+", required=True, metavar="FR", help="U / sqrt(g L), one or more")
    mi.add_argument("--length", type=float, default=1.0,
                    help="hull length L [m] (a file is scaled to it; 0 keeps the file's size; default 1)")
    mi.add_argument("--beam", type=float, default=None, help="Wigley beam B [m] (default L/10)")
    mi.add_argument("--draft", type=float, default=None,
                    help="draft T [m] above the baseline (default L/16 for the Wigley; required for a file)")
    mi.add_argument("--baseline", choices=("keel", "origin"), default="keel",
                    help="the draft's datum for a file: its lowest point (keel) or z = 0 of the file (origin)")
    mi.add_argument("--depth", type=float, default=math.inf, help="water depth [m] (default: deep water)")
    mi.add_argument("--json", action="store_true", help="print a JSON list of {froude, c_w}")


def run(args) -> int:
    from shipsph.diagnostics.thin_ship import michell

    for fr in args.froude:
        if not (fr > 0 and math.isfinite(fr)):
            raise ConfigError(f"--froude {fr}: expected a positive Froude number.")
    if not args.depth > 0:
        raise ConfigError(f"--depth {args.depth}: expected a positive depth in metres (omit it for deep water).")
    offsets, length, wetted, wigley = _hull(args)
    if args.depth < float(-offsets.z[0]):
        raise ConfigError(f"--depth {args.depth:g} m is less than the draft {float(-offsets.z[0]):g} m.")
    rows = michell(offsets, args.froude, length, wetted, depth=args.depth, wigley=wigley)
    if args.json:
        print(json.dumps([{"froude": r.froude, "c_w": r.c_w} for r in rows]))
        return 0
    depth = "deep water" if math.isinf(args.depth) else f"depth {args.depth:g} m"
    print(f"# Michell thin-ship wave resistance: {args.hull}, L = {length:g} m, wetted surface {wetted:.5g} m^2, {depth}")
    print(f"# {'Fr':>6s} {'U [m/s]':>9s} {'R_w [N]':>12s} {'C_w':>12s}")
    for r in rows:
        print(f"  {r.froude:6.3f} {r.speed:9.4f} {r.r_w:12.5g} {r.c_w:12.5e}")
    return 0


def _hull(args):
    """(offsets, length, wetted surface, the exact Wigley's (L, B, T) or None)."""
    from shipsph.geometry import GeometryError, particulars, place_hull, wigley_wetted_surface
    from shipsph.geometry.offsets import hull_offsets, wigley_offsets

    if args.hull == "wigley":
        length = args.length if args.length > 0 else 1.0
        beam = args.beam if args.beam is not None else length / 10.0
        draft = args.draft if args.draft is not None else length / 16.0
        if beam <= 0 or draft <= 0:
            raise ConfigError("--beam and --draft must be positive.")
        return (wigley_offsets(length, beam, draft), length, wigley_wetted_surface(length, beam, draft),
                (length, beam, draft))
    if args.draft is None or args.draft <= 0:
        raise ConfigError(f"--hull {args.hull}: give the draft with --draft (metres, above --baseline).")
    from shipsph.cases.hulls import HullShape, scaled_hull

    scaled = scaled_hull(HullShape(hull=args.hull, length=args.length, draft=args.draft, baseline=args.baseline), 1.0)
    length = scaled.length
    try:
        hull = place_hull(scaled.mesh, args.draft, waterline_z=0.0, x_centre=0.0, baseline=scaled.baseline, name=scaled.name)
    except GeometryError as exc:
        raise ConfigError(f"--hull {args.hull}: {exc}") from None
    wetted = particulars(hull, args.draft, baseline=-args.draft).wetted_surface
    return hull_offsets(hull), length, wetted, None
