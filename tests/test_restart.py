"""Checkpoint and restart: a killed or interrupted run resumes to the uninterrupted answer bit for bit."""

from __future__ import annotations

import json
import random
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from helpers import same_outputs
from shipsph.io import CheckpointError, list_checkpoints, read_checkpoint

CASE = ["dambreak2d", "--set", "geometry.a_over_dx=10", "--set", "run.t_end=1.2",
        "--set", "run.output_interval=0.1", "--set", "run.snapshot_every=4", "--set", "run.progress=true"]


def _cmd(*args):
    return [sys.executable, "-m", "shipsph.cli.main", "run", *CASE, *args]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted run."""
    out = tmp_path_factory.mktemp("reference")
    res = subprocess.run(_cmd("--out", str(out)), capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    return out


def _wait_for(predicate, proc, timeout=120.0):
    t0 = time.monotonic()
    while not predicate():
        assert proc.poll() is None, "the run finished before it could be stopped"
        assert time.monotonic() - t0 < timeout
        time.sleep(0.005)


def test_killed_run_resumes_bit_for_bit(reference, tmp_path):
    out = tmp_path / "killed"
    kill_after = random.Random().randrange(100, 1200, 50)  # the step whose checkpoint we wait for
    proc = subprocess.Popen(_cmd("--out", str(out), "--set", "run.checkpoint_every=50"),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def reached():
        ck = list_checkpoints(out / "checkpoints")
        return bool(ck) and int(ck[-1].stem.split("_")[1]) >= kill_after

    _wait_for(reached, proc)
    proc.kill()
    proc.wait()
    res = subprocess.run(_cmd("--out", str(out), "--resume", "auto"), capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert "resumed from" in res.stderr, f"kill after step {kill_after}: {res.stderr}"
    same_outputs(reference, out)


def test_sigint_leaves_a_valid_checkpoint_and_resumes_bit_for_bit(reference, tmp_path):
    out = tmp_path / "sigint"
    proc = subprocess.Popen(_cmd("--out", str(out), "--set", "run.checkpoint_interval=0"),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)

    def running():
        try:
            st = json.loads((out / "status.json").read_text())
        except (OSError, ValueError):
            return False
        return st["state"] == "running" and st["step"] > 0

    _wait_for(running, proc)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGINT, err
    assert "stopped by SIGINT" in err and "Traceback" not in err
    assert f"Continue with: shipsph run {out / 'case.toml'} --out {out} --resume auto" in err  # keeps every --set
    ck = list_checkpoints(out / "checkpoints")
    assert len(ck) == 1
    arrays, attrs = read_checkpoint(ck[0])
    assert 0 < attrs["time"] < 1.2 and arrays["gid"].size == attrs["n_particles"]
    assert json.loads((out / "status.json").read_text())["state"] == "interrupted"
    res = subprocess.run([sys.executable, "-m", "shipsph.cli.main", "run", str(out / "case.toml"), "--out", str(out),
                          "--resume", "auto"], capture_output=True, text=True)  # as the hint says
    assert res.returncode == 0, res.stderr
    same_outputs(reference, out)
    # the resumed process's wall time is for its own steps: status.json says from which one
    st = json.loads((out / "status.json").read_text())
    assert st["first_step"] == attrs["step"] > 0 and st["threads"] >= 1 and st["ranks"] == 1


def test_checkpoint_is_independent_of_particle_order(tmp_path):
    """Particles are written by global id, so the file does not depend on the in-memory order."""
    from shipsph import cases

    sim = cases.build("dambreak2d", ["geometry.a_over_dx=6", "run.t_end=0.05", "run.output_interval=0.05",
                                     "run.progress=false"])
    sim.run(tmp_path / "a")
    arrays, _ = read_checkpoint(list_checkpoints(tmp_path / "a" / "checkpoints")[-1])
    assert np.all(np.diff(arrays["gid"]) > 0)
    st = sim.model.store
    st.permute(np.random.default_rng(1).permutation(st.n))
    path = sim.write_checkpoint(tmp_path / "b", n_out=0)
    again, _ = read_checkpoint(path)
    for k in arrays:
        assert np.array_equal(arrays[k], again[k]), k


def test_bad_checkpoints_are_refused_with_the_reason(tmp_path):
    from shipsph import cases

    sim = cases.build("dambreak2d", ["geometry.a_over_dx=6", "run.t_end=0.02", "run.output_interval=0.01",
                                     "run.progress=false"])
    sim.run(tmp_path / "a")
    good = list_checkpoints(tmp_path / "a" / "checkpoints")[-1]
    truncated = tmp_path / "checkpoint_000000001.h5"
    truncated.write_bytes(good.read_bytes()[:200])
    with pytest.raises(CheckpointError, match="unreadable checkpoint"):
        read_checkpoint(truncated)
    other = cases.build("dambreak2d", ["geometry.a_over_dx=8", "run.progress=false"])
    with pytest.raises(CheckpointError, match="different problem"):
        other.run(tmp_path / "b", resume=good)
    # --resume auto skips an invalid newest file and takes the one before
    (tmp_path / "a" / "checkpoints" / "checkpoint_999999999.h5").write_bytes(b"garbage")
    from shipsph.io import newest_valid_checkpoint

    assert newest_valid_checkpoint(tmp_path / "a" / "checkpoints") == good


def test_resume_notes_changed_numerics_but_not_a_changed_thread_count(reference, tmp_path):
    """A changed thread count resumes to the same answer (every sum runs in the (cell, id)
    order), so only a change that alters the arithmetic gets the note."""
    import shutil

    for key, note in (("numerics.threads=1", False), ("numerics.cfl=1.4", True)):
        out = tmp_path / key
        shutil.copytree(reference, out)
        ckpts = list_checkpoints(out / "checkpoints")
        for later in ckpts[1:]:
            later.unlink()
        res = subprocess.run(_cmd("--out", str(out), "--resume", "auto", "--set", key), capture_output=True, text=True)
        assert res.returncode == 0, res.stderr
        assert ("changed numerics" in res.stderr) is note, res.stderr
        if not note:
            same_outputs(reference, out)


def _sha256(path) -> str:
    import hashlib

    return hashlib.sha256(path.read_bytes()).hexdigest()


def _failing_checkpoint_writer(fail_on: int, how: str):
    """A write_checkpoint that works until call ``fail_on``, then writes half a file and
    either raises ENOSPC (a full disk) or SIGKILLs its own process (a machine going down)."""
    import errno
    import hashlib
    import os
    from pathlib import Path

    from shipsph.files import atomic_path
    from shipsph.io import write_checkpoint

    calls = []

    def write(path, arrays, attrs):
        calls.append(path)
        if len(calls) < fail_on:
            write_checkpoint(path, arrays, attrs)
            digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()  # what must survive, byte for byte
            Path(path).with_suffix(".sha256").write_text(digest)
            return None
        with atomic_path(path) as tmp:
            Path(tmp).write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 4096)  # the first page of an HDF5 file
            if how == "kill":
                os.kill(os.getpid(), signal.SIGKILL)
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(tmp))

    return write


def test_a_full_disk_stops_the_run_with_exit_3_and_the_last_checkpoint_resumes_bit_for_bit(
        reference, tmp_path, monkeypatch, capsys):
    from shipsph.cli.main import main
    from shipsph.simulation import writers

    out = tmp_path / "full"
    monkeypatch.setattr(writers, "write_checkpoint", _failing_checkpoint_writer(3, "enospc"))
    code = main(["run", *CASE, "--out", str(out), "--set", "run.checkpoint_every=200"])
    err = capsys.readouterr().err
    assert code == 3, err
    assert "No space left on device" in err and "checkpoint_000000400.h5" in err and "--resume auto" in err
    assert "Traceback" not in err
    kept = list_checkpoints(out / "checkpoints")
    assert [p.name for p in kept][-1] == "checkpoint_000000400.h5"
    assert not list((out / "checkpoints").glob(".*tmp*")), "the half-written file was left behind"
    read_checkpoint(kept[-1])  # whole, and the bytes it had when it was written
    assert _sha256(kept[-1]) == kept[-1].with_suffix(".sha256").read_text()
    monkeypatch.undo()
    assert main(["run", *CASE, "--out", str(out), "--resume", "auto"]) == 0
    same_outputs(reference, out)


def test_a_process_killed_while_it_writes_a_checkpoint_resumes_from_the_one_before(reference, tmp_path):
    out = tmp_path / "killed_in_write"
    script = ("import sys; sys.path.insert(0, %r); import test_restart as t; from shipsph.simulation import writers; "
              "writers.write_checkpoint = t._failing_checkpoint_writer(3, 'kill'); from shipsph.cli.main import main; "
              "sys.exit(main(sys.argv[1:]))") % str(__import__("pathlib").Path(__file__).parent)
    proc = subprocess.run([sys.executable, "-c", script, "run", *CASE, "--out", str(out),
                           "--set", "run.checkpoint_every=200"], capture_output=True, text=True)
    assert proc.returncode == -signal.SIGKILL, proc.stderr
    assert [p.name for p in list_checkpoints(out / "checkpoints")][-1] == "checkpoint_000000400.h5"
    assert list((out / "checkpoints").glob(".*tmp*")), "expected the killed writer's temporary file"
    survivor = out / "checkpoints" / "checkpoint_000000400.h5"
    assert _sha256(survivor) == survivor.with_suffix(".sha256").read_text()
    # a corrupt newest checkpoint (as a non-atomic copy would leave) is skipped with a warning
    (out / "checkpoints" / "checkpoint_000000600.h5").write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 100)
    res = subprocess.run(_cmd("--out", str(out), "--resume", "auto"), capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert "warning: skipping checkpoint checkpoint_000000600.h5" in res.stderr
    assert "resumed from" in res.stderr and "checkpoint_000000400.h5" in res.stderr
    same_outputs(reference, out)


@pytest.mark.parametrize("t_short", ["0.6", "0.65"])
def test_a_finished_run_extended_gives_the_straight_run_bit_for_bit(reference, tmp_path, t_short):
    """0.65 lies off the output grid (its last step is cut short by t_end alone) and 0.6 one
    ulp below 6 x 0.1: the final checkpoint holds the state before such a step, so the
    extended run takes the steps of the straight one."""
    out = tmp_path / f"extended_{t_short}"
    short = subprocess.run(_cmd("--out", str(out), "--set", f"run.t_end={t_short}"), capture_output=True, text=True)
    assert short.returncode == 0, short.stderr
    res = subprocess.run(_cmd("--out", str(out), "--resume", "auto"), capture_output=True, text=True)
    assert res.returncode == 0 and "resumed from" in res.stderr, res.stderr
    same_outputs(reference, out)


def test_a_run_stopped_by_max_steps_and_resumed_gives_the_straight_run_bit_for_bit(reference, tmp_path):
    """run.max_steps ends a run off the output grid with a last row and snapshot; they are not
    outputs of the schedule (counted, they moved every later output time of the resumed run by
    one interval), and the resumed run writes that output at its own time in their place."""
    out = tmp_path / "max_steps"
    short = subprocess.run(_cmd("--out", str(out), "--set", "run.max_steps=333"), capture_output=True, text=True)
    assert short.returncode == 0, short.stderr
    res = subprocess.run(_cmd("--out", str(out), "--resume", "auto"), capture_output=True, text=True)
    assert res.returncode == 0 and "resumed from" in res.stderr, res.stderr
    same_outputs(reference, out)


def test_a_runs_checkpoint_loads_back_into_its_rebuilt_case(tmp_path):
    """postprocess.load_checkpoint: the case from the run's case.toml with the checkpoint's
    particles and time (what the validation scripts measure wall terms on)."""
    from shipsph import cases
    from shipsph.config import ConfigError
    from shipsph.postprocess import load_checkpoint

    sim = cases.build("dambreak2d", ["geometry.a_over_dx=6", "run.t_end=0.02", "run.output_interval=0.01",
                                     "run.progress=false"])
    sim.run(tmp_path / "a")
    again, path = load_checkpoint(tmp_path / "a")
    assert path == list_checkpoints(tmp_path / "a" / "checkpoints")[-1]
    assert again.model.time == sim.model.time and again.model.store.n == sim.model.store.n
    order = np.argsort(sim.model.store.ids)
    back = np.argsort(again.model.store.ids)
    assert np.array_equal(sim.model.state[:, order], again.model.state[:, back])
    with pytest.raises(ConfigError, match="no checkpoints"):
        load_checkpoint(tmp_path)


def test_a_key_newer_than_the_checkpoint_is_noted_when_its_value_differs_from_what_came_before():
    """A checkpoint written before a [numerics] key existed ran as the key's global default does;
    a case that defaults to another value since (towing: numerics.wall_impedance) resumes with a note."""
    from shipsph.cases import load_config
    from shipsph.simulation.runner import _changed_numerics

    towing = load_config("towing")
    older = "\n".join(line for line in towing.to_toml().splitlines() if not line.startswith("wall_impedance"))
    assert _changed_numerics(older, towing) == "wall_impedance: 'element' (before the key existed) -> 'filtered'"
    assert _changed_numerics(towing.to_toml(), towing) == ""
    tank = load_config("hydrostatic2d")
    older = "\n".join(line for line in tank.to_toml().splitlines() if not line.startswith("wall_impedance"))
    assert _changed_numerics(older, tank) == ""  # the global default: what the code did before the key
