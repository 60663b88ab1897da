"""The cost of a thin-part treatment on a towing case: the same Wigley built twice, with a key at
two values, stepped alternately in one process. By default the centre-plane blocking (METHOD
2.4 R3, ``numerics.centre_plane_blocking``); ``--toggle numerics.far_side_pressure=own,image``
measures the far face's wall pressure read from the images' velocity.

    python benchmarks/bench_thin_parts.py --draft-over-dx 4 --depth 0.3 --steps 10 --rounds 2
    python benchmarks/bench_thin_parts.py --draft-over-dx 3 --toggle numerics.far_side_pressure=own,image

Reports seconds per step of each, their ratio (second over first) and, for the blocking, how
many particles the profile's raster flags (``near``) against how many have a pair through it
(the blocking loops' targets). Not a timed test: the machines are shared, compare the ratio
measured in one run.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--draft-over-dx", type=float, default=4)
    ap.add_argument("--depth", type=float, default=0.3, help="water depth [L]")
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--toggle", default="numerics.centre_plane_blocking=false,true", metavar="KEY=A,B")
    args = ap.parse_args()
    key, values = args.toggle.split("=", 1)
    first, second = values.split(",")
    from shipsph import cases
    from shipsph.backend import get_threads
    from shipsph.gather import scan_frame
    from shipsph.gather.blocking import split_by_profile
    from shipsph.physics import pack_params

    sims = {}
    for on, value in ((False, first), (True, second)):
        sims[on] = cases.build("towing", [f"geometry.draft_over_dx={args.draft_over_dx:g}", f"geometry.depth={args.depth:g}",
                                          f"{key}={value}", f"numerics.threads={args.threads}", "run.progress=false"])
        for _ in range(2):  # compile and warm up
            sims[on].model.step()
    wall = {False: 0.0, True: 0.0}
    for _ in range(args.rounds):
        for on in (False, True):
            m = sims[on].model
            t0 = time.perf_counter()
            for _ in range(args.steps):
                m.step()
            wall[on] += time.perf_counter() - t0
    m = sims[True].model
    tg = m.targets
    n = args.steps * args.rounds
    res = {"case": "towing", "draft_over_dx": args.draft_over_dx, "depth": args.depth, "threads": int(get_threads()),
           "particles": int(tg.size), "toggle": key, f"seconds_per_step_{first}": wall[False] / n,
           f"seconds_per_step_{second}": wall[True] / n, f"ratio_{second}_over_{first}": wall[True] / wall[False]}
    if key == "numerics.centre_plane_blocking":
        prm = pack_params(m.scheme, gravity=m.gravity(0.0))
        _, near = m.profile.split(m.store.data, tg)
        _, blocked = split_by_profile(m.store.data, m.cells, prm, scan_frame(m.cells, prm), tg, m.profile)
        res.update(near_profile=int(near.size), with_a_pair_through_it=int(blocked.size))
    print(json.dumps(res))


if __name__ == "__main__":
    main()
