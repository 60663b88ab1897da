"""``shipsph``: run, post, check, cases, info, doctor.

User mistakes (bad case file, unknown key, a run that blows up) print one paragraph and
exit with status 2 (3 for a blow-up or an output that cannot be written, e.g. a full disk);
internal errors keep their traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import sys
from pathlib import Path

from shipsph import __version__, memory
from shipsph.cli import theory
from shipsph.config import ConfigError

EXIT_USER = 2
EXIT_BLOWUP = 3  # the run stopped: a blow-up, or an output it could not write (a full disk)
EXIT_SIGNAL = 128  # + signal number, as a shell reports it


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="shipsph", description="delta-SPH free-surface solver for ship flows")
    p.add_argument("--version", action="version", version=f"shipsph {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a built-in case or a case file")
    run.add_argument("case", help="built-in case name (see `shipsph cases`) or a .toml case file")
    run.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                     help="override one configuration value (repeatable)")
    run.add_argument("--out", default=None, help="output folder (default: results/CASE)")
    run.add_argument("--resume", default=None, metavar="auto|PATH",
                     help="continue from the newest valid checkpoint in OUT/checkpoints (auto) or from PATH")
    run.add_argument("--figure", action="store_true", help="save a picture of the final state")
    run.add_argument("--no-report", action="store_true",
                     help="ships and breaking cases: skip the report (post/ and post/report.md) written after the run")
    run.add_argument("--force", action="store_true",
                     help="build the case even if its estimated memory exceeds what this machine has free")
    post = sub.add_parser("post", help="recompute wave fields, cuts and figures from a run's saved output")
    post.add_argument("run_dir", help="the run's output folder (holds case.toml and the snapshots)")
    post.add_argument("--window", type=float, default=None, metavar="T0",
                      help="average the wave field over the snapshots with t >= T0 [s] (default: the last 40 %%)")
    post.add_argument("--window-end", type=float, default=None, metavar="T1",
                      help="and t <= T1 [s] (default: the last snapshot)")
    post.add_argument("--cut-y", type=float, action="append", default=[], metavar="Y",
                      help="y [m] of a longitudinal wave cut (repeatable; 3D)")
    post.add_argument("--slab-x", type=float, default=None, metavar="X", help="x [m] of the transverse cut (3D)")
    post.add_argument("--surface", action="store_true",
                      help="3D: also triangulate the free surface of every snapshot (the colour function's iso-surface, "
                           "VTKHDF PolyData with elevation and |vorticity|) into post/surface/; needs VTK")
    chk = sub.add_parser("check", help="validate a case and print its size and cost")
    chk.add_argument("case")
    chk.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    chk.add_argument("--breaking", action="store_true",
                     help="ship and flare cases: run (once; cached) a quick 2D+t of the bow, measure its plunging jet "
                          "and check dx < H_pj/20 (seed eq. 12)")
    sub.add_parser("cases", help="list the built-in cases")
    sub.add_parser("info", help="version, threading and MPI availability")
    theory.add_parser(sub)
    doc = sub.add_parser("doctor", help="check this set-up: threads, numba cache, memory, MPI across 2 ranks, disk")
    doc.add_argument("--out", default="results", help="the output folder whose disk is checked (default: results)")
    return p


def main(argv=None) -> int:
    from shipsph.io import CheckpointError
    from shipsph.parallel import get_comm

    args = _parser().parse_args(argv)
    comm = get_comm()
    try:
        return {"run": _run, "post": _post, "check": _check, "cases": _cases, "info": _info,
                "doctor": _doctor, "theory": theory.run}[args.command](args)
    except (ConfigError, CheckpointError) as exc:  # raised alike on every rank
        _say(f"shipsph: error: {exc}")
        return EXIT_USER
    except KeyboardInterrupt:
        _say("shipsph: interrupted")
        return 130
    except BaseException:
        if comm.size > 1:  # an internal error on one rank must not leave the others waiting
            import traceback

            traceback.print_exc()
            print(f"shipsph: rank {comm.rank} failed; aborting all {comm.size} ranks", file=sys.stderr)
            comm.abort(1)
        raise


def _say(text: str) -> None:
    """Print a user-facing line once (rank 0) to stderr."""
    from shipsph.parallel import get_comm

    if get_comm().rank == 0:
        print(text, file=sys.stderr)


def _warm_up_compilation(comm) -> None:
    """Rank 0 compiles (or loads) every kernel before the others start, so that ranks do
    not race to write the same numba cache files."""
    if comm.size == 1:
        return
    if comm.rank == 0:
        from shipsph import cases
        from shipsph.parallel import comm as comm_module

        saved, comm_module._COMM = comm_module._COMM, comm_module.SerialComm()
        try:
            for case in ("dambreak3d", "dambreak2d"):
                sim = cases.build(case, ["geometry.a_over_dx=4", "run.progress=false"])
                sim.model.step()
                sim.model.refresh_derived()
        finally:
            comm_module._COMM = saved
    comm.barrier()


def _post(args) -> int:
    from shipsph.postprocess import post

    run_dir = Path(args.run_dir)
    summary = post(run_dir, window_start=args.window, cuts_y=args.cut_y, slab_x=args.slab_x,
                   window_end=args.window_end, surface=args.surface)
    print(json.dumps(summary, indent=1, default=float))
    print(f"figures and waves.npz in {run_dir / 'post'}", file=sys.stderr)
    ship = "resistance" in summary
    if (ship or "overturning" in summary) and (run_dir / "status.json").is_file():  # the report follows the new window
        status = json.loads((run_dir / "status.json").read_text())
        _write_report(run_dir, summary, ship, status.get("threads"), int(status.get("ranks") or 1))
    return 0


def _run(args) -> int:
    from shipsph import cases
    from shipsph.parallel import get_comm
    from shipsph.simulation import OutputError, RunInterrupted, SimulationError

    comm = get_comm()
    cfg = cases.load_config(args.case, args.set)
    _warm_up_compilation(comm)
    memory.share_among(comm.ranks_per_node())  # every rank builds the whole case before the slabs are cut
    with memory.unlimited() if args.force else contextlib.nullcontext():
        sim = cases.build(cfg)
    out = Path(args.out) if args.out else Path("results") / cfg.case
    n_total = comm.allreduce(sim.model.store.n, "sum") if comm.size > 1 else sim.model.store.n
    ranks = f" on {comm.size} MPI ranks" if comm.size > 1 else ""
    _say(f"shipsph {__version__}: {cfg.case}, {n_total} particles, {sim.model.walls.n} wall elements{ranks} -> {out}")
    try:
        result = sim.run(out, resume=args.resume)
    except SimulationError as exc:
        _say(f"shipsph: error: {exc} The offending particles and the last good state are in {out / 'failure'}.")
        return EXIT_BLOWUP
    except OutputError as exc:
        print(f"shipsph: error: {exc}", file=sys.stderr)  # the writing rank saw it, maybe not rank 0
        if comm.size > 1:  # the other ranks wait in a collective for the one that stopped
            comm.abort(EXIT_BLOWUP)
        return EXIT_BLOWUP
    except RunInterrupted as exc:
        # the run's own resolved case file: it holds every --set, where the original case and
        # --resume auto would quietly drop a [numerics] override (those may change on a resume)
        _say(f"shipsph: {exc}. Continue with: shipsph run {out / 'case.toml'} --out {out} --resume auto")
        return EXIT_SIGNAL + exc.signum
    if comm.rank != 0:
        return 0
    if result.resumed_from is not None:
        print(f"resumed from {result.resumed_from}", file=sys.stderr)
    if not result.rows:
        print(f"nothing to do: the checkpoint is already at t_end = {cfg.run.t_end} s", file=sys.stderr)
        return 0
    last = result.rows[-1]
    print(f"done: t = {last['time']:.4g} s in {result.steps} steps, {result.wall_seconds:.1f} s wall; "
          f"max|u| = {last['max_u']:.3g} m/s, clamp events {last['clamp_events']}, "
          f"inside walls {last['inside_walls']}", file=sys.stderr)
    if args.figure:
        from shipsph.io.figures import plot_particles

        path = out / "final_state.png"
        plot_particles(result.view or sim.model, path, title=f"{cfg.case}, t = {sim.model.time:.3f} s")
        print(f"figure: {path}", file=sys.stderr)
    if not args.no_report:
        from shipsph.postprocess import is_breaking, is_ship

        if is_ship(sim) or is_breaking(sim):
            _report(out, comm.size, ship=is_ship(sim))
    return 0


def _report(out: Path, ranks: int, ship: bool = True) -> None:
    """A ship run ends with its wave report, a breaking case with its breaking report: what
    ``shipsph post`` makes, and report.md."""
    from shipsph.backend import get_threads
    from shipsph.postprocess import post

    what = "wave field, cuts, hull profile, resistance" if ship else "the breaking measures, figures"
    print(f"post-processing: {what} ...", file=sys.stderr)
    _write_report(out, post(out), ship, get_threads(), ranks)


def _write_report(out: Path, summary: dict, ship: bool, threads: int | None, ranks: int) -> None:
    """report.md from ``post``'s summary (a ship's or a breaking case's), and its headline."""
    from shipsph.report import write_breaking_report, write_report

    if not ship:
        path = write_breaking_report(out, summary, threads=threads, ranks=ranks)
        print(f"report: {path} (overturning {summary.get('overturning')}, H_pj / H "
              f"{summary.get('plunging_jet_height_over_H', float('nan')):.3g})", file=sys.stderr)
        return
    path = write_report(out, summary, threads=threads, ranks=ranks)
    res = summary.get("resistance", {})
    print(f"report: {path} (C_T {res.get('c_pressure_mean', float('nan')):.3g}, C_w from the cuts "
          f"{res.get('c_w_cuts') or float('nan'):.3g}, Michell {res.get('c_w_michell', float('nan')):.3g})", file=sys.stderr)


def _check(args) -> int:
    from shipsph import cases
    from shipsph.backend import get_threads
    from shipsph.cases.size import Size, describe, size

    cfg = cases.load_config(args.case, args.set)
    threads = get_threads()
    layered = getattr(cfg.geometry, "layered", None)
    if layered is None:
        counts, beside = size(cfg), None
    else:  # the same case on the other lattice beside it (a layered one split from the uniform estimate)
        other = cases.load_config(args.case, args.set + [f"geometry.layered={str(not layered).lower()}"])
        if layered:
            beside = _or_error(lambda: size(other))
            counts = size(cfg, uniform=beside if isinstance(beside, Size) else None)
        else:
            counts = size(cfg)
            beside = _or_error(lambda: size(other, uniform=counts, quick=True))
    out = {"case": cfg.case, **describe(cfg, counts, threads)}
    if beside is not None:
        out["uniform" if layered else "layered"] = (describe(other, beside, threads) if isinstance(beside, Size)
                                                    else {"error": str(beside)})
    out["config_sha256"] = cfg.digest()
    from shipsph.cases.advisor import breaking_advice

    def size_of(c):
        d = describe(c, size(c), threads)
        return d["particles"], d["estimated_run_time_s"]

    advice = breaking_advice(cfg, size_of, run=args.breaking)
    if advice is not None:
        out["breaking"] = advice
        if advice["advice"].startswith("warning"):
            _say(f"shipsph: {advice['advice']}")
    print(json.dumps(out, indent=1))
    planned, available = counts.planned_bytes(), memory.available_bytes()
    if planned > available:  # what `run` would say when it allocates
        what = f"particles and {counts.wall_elements:.3g} wall elements"
        exc = memory.TooLarge(what, counts.particles, planned, available, memory.sharing())
        _say(f"shipsph: error: a run would be refused: {cases.too_large(cfg, exc)}")
        return 2
    return 0


def _or_error(compute):
    """compute() or the ConfigError it raised (shown in place of its result)."""
    try:
        return compute()
    except ConfigError as exc:
        return exc


def _cases(args) -> int:
    from shipsph import cases

    for name, desc in cases.list_cases().items():
        print(f"{name:16s} {desc}")
    return 0


def _doctor(args) -> int:
    from shipsph.cli.doctor import doctor

    return doctor(Path(args.out))


def _info(args) -> int:
    from shipsph.backend import threading_info

    try:
        import mpi4py  # noqa: F401

        mpi = f"mpi4py {mpi4py.__version__}"
    except ImportError:
        mpi = "not installed (pip install 'shipsph[mpi]')"
    print(json.dumps({"shipsph": __version__, **threading_info(), "mpi": mpi}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
