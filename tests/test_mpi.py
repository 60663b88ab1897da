"""The parallel engine under mpiexec: the same answer on any rank count, restart across
rank counts, load balancing (METHOD.md 8, 9.9). Oversubscribed ranks are fine on 2 cores."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from shipsph.io import list_checkpoints, read_checkpoint

pytestmark = pytest.mark.mpi
mpi4py = pytest.importorskip("mpi4py", reason="the MPI tests need the mpi extra: pip install 'shipsph[mpi]'")
MPIEXEC = shutil.which("mpiexec", path=str(Path(sys.executable).parent)) or shutil.which("mpiexec")

CASE = ["dambreak3d", "--set", "geometry.a_over_dx=6", "--set", "run.t_end=1.0", "--set", "run.output_interval=0.02",
        "--set", "run.balance_every=10", "--set", "run.progress=false", "--set", "run.snapshot_every=0"]


def _run(ranks: int, out: Path, *extra, threads: int = 1, timeout: int = 300):
    env = dict(os.environ, NUMBA_NUM_THREADS="2")
    cmd = [MPIEXEC, "-n", str(ranks), sys.executable, "-m", "shipsph.cli.main", "run", *CASE,
           "--set", f"numerics.threads={threads}", "--out", str(out), *extra]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    assert res.returncode == 0, res.stderr[-3000:]
    return res


def _final(out: Path):
    return read_checkpoint(list_checkpoints(out / "checkpoints")[-1])


@pytest.fixture(scope="module")
def serial_200(tmp_path_factory):
    out = tmp_path_factory.mktemp("mpi") / "r1t1"
    _run(1, out, "--set", "run.max_steps=200")
    return out


@pytest.mark.parametrize("ranks,threads", [(1, 2), (2, 1), (3, 1), (4, 1), (2, 2)])
def test_same_particles_on_any_number_of_ranks_and_threads(serial_200, tmp_path, ranks, threads):
    out = tmp_path / f"r{ranks}t{threads}"
    _run(ranks, out, "--set", "run.max_steps=200", threads=threads)
    ref, ref_attrs = _final(serial_200)
    got, attrs = _final(out)
    assert attrs["step"] == ref_attrs["step"] == 200 and attrs["time"] == ref_attrs["time"]
    assert np.array_equal(got["gid"], ref["gid"])  # every particle still there, once
    assert got["data"].shape == ref["data"].shape
    # bitwise: the halos follow their owners' arithmetic and every sum runs in the serial order
    assert np.array_equal(got["data"], ref["data"])
    assert (out / "diagnostics.csv").read_text() == (serial_200 / "diagnostics.csv").read_text()
    assert got["data"][7].sum() == ref["data"][7].sum()  # mass, exactly


def test_checkpoint_from_four_ranks_resumes_on_two_and_one(serial_200, tmp_path):
    four = tmp_path / "four"
    # stop at an output time (t_end = 0.1 s, step ~80): the schedule is that of the long run
    _run(4, four, "--set", "run.t_end=0.1", "--set", "run.checkpoint_every=30")
    for ranks in (2, 1):
        out = tmp_path / f"resume{ranks}"
        shutil.copytree(four, out)
        res = _run(ranks, out, "--set", "run.max_steps=200", "--resume", "auto")  # t_end back to 1.0
        assert "resumed from" in res.stderr
        got, attrs = _final(out)
        ref, _ = _final(serial_200)
        assert attrs["step"] == 200
        assert np.array_equal(got["data"], ref["data"]), ranks
        assert (out / "diagnostics.csv").read_text() == (serial_200 / "diagnostics.csv").read_text()


def test_diffusive_balancer_evens_a_skewed_start_and_keeps_the_answer(tmp_path):
    """All water in the first quarter of the tank: the balancer spreads it over 4 ranks."""
    script = tmp_path / "balance.py"
    script.write_text(f'''
import json, numpy as np
from shipsph import cases
from shipsph.parallel import get_comm
comm = get_comm()
sim = cases.build("dambreak3d", ["geometry.a_over_dx=8", "geometry.tank_length=4", "run.balance_every=0"])
m = sim.model
counts = lambda: comm.allgather(int(m.store.n))
history = [counts()]
for call in range(8):
    m.balance()
    m.prepare()          # migration to the new slabs
    m.drop_ghosts()
    history.append(counts())
if comm.rank == 0:
    json.dump({{"history": history, "bounds": m.domain.slabs.bounds.tolist(),
               "seconds": m.balancer.seconds}}, open("{tmp_path / 'balance.json'}", "w"))
''')
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    res = subprocess.run([MPIEXEC, "-n", "4", sys.executable, str(script)], capture_output=True, text=True,
                         timeout=300, env=env)
    assert res.returncode == 0, res.stderr[-3000:]
    import json

    doc = json.loads((tmp_path / "balance.json").read_text())
    first, last = np.array(doc["history"][0]), np.array(doc["history"][-1])
    assert first.sum() == last.sum()  # no particle lost or doubled by migration
    mean = first.mean()
    assert first.max() > 1.5 * mean  # the start really is skewed
    # converged to the plane granularity: every rank within threshold + one plane of the mean
    plane = 8 * 8 * 16  # particles in one cell plane of the column (a/dx = 8, width a, height 2a, 0.6R cells)
    assert np.abs(last - mean).max() <= 0.1 * mean + plane, doc
    calls = next(i for i, h in enumerate(doc["history"]) if np.abs(np.array(h) - mean).max() <= 0.1 * mean + plane)
    assert calls <= 5, doc


def test_slab_diffusion_converges_on_fine_planes():
    from shipsph.parallel import Slabs

    counts = np.zeros(200)
    counts[:50] = 100.0  # all the load in the first quarter
    s = Slabs(200, 4, 0, 2).balanced(np.ones(200))  # equal widths: rank 0 holds everything
    history = [s.loads(counts)]
    for _ in range(12):
        s = s.diffused(counts, 0.1)
        history.append(s.loads(counts))
    loads = history[-1]
    assert loads.sum() == counts.sum()
    assert np.abs(loads - loads.mean()).max() <= 0.1 * loads.mean() + 100.0
    assert np.all(np.diff(s.bounds) >= 2)


def test_an_exception_on_one_rank_aborts_every_rank_promptly(tmp_path):
    """Rank 1 fails inside the run while rank 0 waits in a collective: no hang."""
    script = tmp_path / "fail.py"
    script.write_text('''
import sys
import shipsph.cli.main as cli
from shipsph.parallel import get_comm
comm = get_comm()
def broken(args):
    if comm.rank == 1:
        raise RuntimeError("deliberate failure on rank 1")
    comm.barrier()  # rank 0 would wait here for ever without the abort
    return 0
cli._run = broken
sys.exit(cli.main(["run", "dambreak2d"]))
''')
    res = subprocess.run([MPIEXEC, "-n", "2", sys.executable, str(script)], capture_output=True, text=True, timeout=120)
    assert res.returncode != 0
    assert "deliberate failure on rank 1" in res.stderr and "aborting all 2 ranks" in res.stderr


STREAM = ["channel3d", "--set", "geometry.length=2.0", "--set", "run.t_end=3", "--set", "run.output_interval=0.1",
          "--set", "run.progress=false", "--set", "run.snapshot_every=0", "--set", "run.balance_every=10",
          "--set", "run.max_steps=300"]


def _run_stream(ranks: int, out: Path):
    env = dict(os.environ, NUMBA_NUM_THREADS="2")
    cmd = [MPIEXEC, "-n", str(ranks), sys.executable, "-m", "shipsph.cli.main", "run", *STREAM,
           "--set", "numerics.threads=1", "--out", str(out)]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
    assert res.returncode == 0, res.stderr[-3000:]
    return out


@pytest.fixture(scope="module")
def serial_stream(tmp_path_factory):
    return _run_stream(1, tmp_path_factory.mktemp("stream") / "r1")


@pytest.mark.parametrize("ranks", [2, 3])
def test_channel_with_buffers_same_answer_on_ranks(serial_stream, tmp_path, ranks):
    """Inflow conversion, outflow capture and deletion on whichever rank owns the particle:
    the ids and the state are the same as in the serial run, bit for bit."""
    ref, ref_attrs = _final(serial_stream)
    got, attrs = _final(_run_stream(ranks, tmp_path / f"r{ranks}"))
    assert ref_attrs["openings_created"] > 500 and ref_attrs["openings_deleted"] > 500  # the buffers worked
    assert np.array_equal(got["gid"], ref["gid"]) and np.array_equal(got["kind"], ref["kind"])
    assert np.array_equal(got["data"], ref["data"])
    for k in ("openings_created", "openings_deleted"):
        assert attrs[k] == ref_attrs[k]
    for k in ("openings_volume_in", "openings_volume_out"):  # sums over ranks: equal to round-off
        assert attrs[k] == pytest.approx(ref_attrs[k], rel=1e-12)


LAYERED = ["channel3d", "--set", "geometry.length=2.0", "--set", "geometry.depth_over_dx=12", "--set", "geometry.layered=true",
           "--set", "run.t_end=3", "--set", "run.output_interval=0.05", "--set", "run.progress=false",
           "--set", "run.snapshot_every=0", "--set", "run.balance_every=10", "--set", "run.checkpoint_every=60",
           "--set", "run.checkpoints_kept=10"]


def _run_layered(ranks: int, out: Path, *extra):
    env = dict(os.environ, NUMBA_NUM_THREADS="2")
    cmd = [MPIEXEC, "-n", str(ranks), sys.executable, "-m", "shipsph.cli.main", "run", *LAYERED,
           "--set", "numerics.threads=1", "--out", str(out), *extra]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
    assert res.returncode == 0, res.stderr[-3000:]
    return res


def test_layered_channel_same_answer_on_one_two_three_ranks_and_after_a_restart(tmp_path):
    """Two lattices, two particle masses, inflow copies of both: the ids, kinds and state are
    those of the serial run, bit for bit, on 2 and 3 ranks and resumed from a mid-run checkpoint
    (a checkpoint at step 60 written by the serial run)."""
    serial = tmp_path / "r1"
    _run_layered(1, serial, "--set", "run.max_steps=180")
    ref, ref_attrs = _final(serial)
    assert ref_attrs["step"] == 180 and ref_attrs["openings_created"] > 100
    masses = np.unique(np.round(ref["data"][7] / ref["data"][7].min(), 1))
    assert len(masses) >= 2 and masses.max() > 3.0  # both layers' masses present (1.5^3 = 3.4)
    for ranks in (2, 3):
        out = tmp_path / f"r{ranks}"
        _run_layered(ranks, out, "--set", "run.max_steps=180")
        got, _ = _final(out)
        assert np.array_equal(got["gid"], ref["gid"]) and np.array_equal(got["data"], ref["data"]), ranks
    again = tmp_path / "again"
    shutil.copytree(serial, again)
    ckpts = list_checkpoints(again / "checkpoints")
    for later in ckpts[1:]:  # keep the first (step 60) only
        later.unlink()
    res = _run_layered(1, again, "--set", "run.max_steps=180", "--resume", "auto")
    assert "resumed from" in res.stderr
    got, attrs = _final(again)
    assert attrs["step"] == 180 and np.array_equal(got["data"], ref["data"])
    # serial both: every column bit for bit (on several ranks the buffer volumes are sums over
    # ranks, equal to round-off, as in test_channel_with_buffers_same_answer_on_ranks)
    assert (again / "diagnostics.csv").read_text() == (serial / "diagnostics.csv").read_text()


FLARE = ["flare2dt", "--set", "geometry.depth_over_dx=10", "--set", "geometry.width=12", "--set", "geometry.sponge_length=1",
         "--set", "run.t_end=0.4", "--set", "run.output_interval=0.05", "--set", "run.progress=false",
         "--set", "run.snapshot_every=0", "--set", "run.balance_every=10", "--set", "numerics.threads=1", "--no-report"]


def test_a_deforming_wall_gives_the_same_answer_on_one_two_and_three_ranks(tmp_path):
    """The 2D+t flare's contour is made from the time on every rank: the slabs see the same
    walls, and the particles are those of the serial run, bit for bit."""
    env = dict(os.environ, NUMBA_NUM_THREADS="2")
    finals = []
    for ranks in (1, 2, 3):
        out = tmp_path / f"r{ranks}"
        cmd = [MPIEXEC, "-n", str(ranks), sys.executable, "-m", "shipsph.cli.main", "run", *FLARE, "--out", str(out)]
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
        assert res.returncode == 0, res.stderr[-3000:]
        finals.append(_final(out))
    (ref, ref_attrs), others = finals[0], finals[1:]
    assert ref_attrs["step"] > 100 and ref_attrs["clamp_events"] > 0  # the wall moved into the water
    for got, attrs in others:
        assert np.array_equal(got["gid"], ref["gid"]) and np.array_equal(got["data"], ref["data"])
        assert attrs["clamp_events"] == ref_attrs["clamp_events"]


FLARE3D = ["flare3d", "--set", "geometry.depth_over_dx=4", "--set", "geometry.length=8", "--set", "geometry.width=7",
           "--set", "geometry.wall_height=2", "--set", "geometry.ramp_time=0.5", "--set", "run.max_steps=60",
           "--set", "run.output_interval=0.1", "--set", "run.progress=false", "--set", "run.snapshot_every=0",
           "--set", "run.balance_every=10", "--set", "numerics.threads=1", "--no-report"]


def test_the_3d_flared_channel_gives_the_same_answer_on_one_and_three_ranks(tmp_path):
    """The flare wall cuts the lattices and the buffers the same way on every rank (a function of
    position): the particles after 60 steps are those of the serial run, bit for bit."""
    env = dict(os.environ, NUMBA_NUM_THREADS="2")
    finals = []
    for ranks in (1, 3):
        out = tmp_path / f"r{ranks}"
        cmd = [MPIEXEC, "-n", str(ranks), sys.executable, "-m", "shipsph.cli.main", "run", *FLARE3D, "--out", str(out)]
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
        assert res.returncode == 0, res.stderr[-3000:]
        finals.append(_final(out))
    (ref, ref_attrs), (got, attrs) = finals
    assert ref_attrs["step"] == 60 and ref_attrs["openings_created"] > 0  # the stream has started to enter
    assert np.array_equal(got["gid"], ref["gid"]) and np.array_equal(got["data"], ref["data"])
