"""The command line: run writes the documented outputs; mistakes exit non-zero without a traceback."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

from shipsph.io import read_vtkhdf

REQUIRED_COLUMNS = {"time", "dt", "n_particles", "mass", "e_kin", "max_u", "rho_min", "rho_max",
                    "clamp_events", "inside_walls"}
SNAPSHOT_FIELDS = {"velocity", "pressure", "density", "kind", "global_id", "volume"}


def shipsph(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "shipsph.cli.main", *args], capture_output=True, text=True, cwd=cwd)


def test_run_writes_snapshots_and_diagnostics(tmp_path):
    out = tmp_path / "db"
    res = shipsph("run", "dambreak2d", "--set", "geometry.a_over_dx=8", "--set", "run.t_end=0.02",
                  "--set", "run.output_interval=0.01", "--out", str(out), "--figure")
    assert res.returncode == 0, res.stderr
    rows = list(csv.DictReader((out / "diagnostics.csv").open()))
    assert REQUIRED_COLUMNS | {"front_x"} <= set(rows[0])
    assert [float(r["time"]) for r in rows] == [0.0, 0.01, 0.02]
    series = json.loads((out / "particles.vtkhdf.series").read_text())
    assert series["files"][0]["time"] == 0.0
    pts, fields, t = read_vtkhdf(out / series["files"][0]["name"])
    assert SNAPSHOT_FIELDS <= set(fields) and t == 0.0
    assert pts.shape[0] == int(rows[0]["n_particles"])
    assert np.unique(fields["global_id"]).size == pts.shape[0]
    assert (out / "final_state.png").stat().st_size > 1000
    assert (out / "case.toml").exists()


def test_user_mistakes_exit_2_without_traceback():
    for args in (["run", "nosuchcase"], ["run", "dambreak2d", "--set", "numerics.cfl=-2"],
                 ["check", "missing.toml"]):
        res = shipsph(*args)
        assert res.returncode == 2
        assert "Traceback" not in res.stderr and "error:" in res.stderr


def test_cases_and_info():
    res = shipsph("cases")
    assert res.returncode == 0 and "dambreak3d" in res.stdout
    info = json.loads(shipsph("info").stdout)
    assert info["threads"] >= 1 and "threading_layer" in info


def test_blow_up_is_caught_with_a_clear_message(tmp_path):
    res = shipsph("run", "hydrostatic2d", "--set", "geometry.depth_over_dx=10", "--set", "numerics.cfl=20", "--set", "numerics.c0_factor=2",
                  "--set", "run.t_end=1.0", "--out", str(tmp_path / "bad"))
    assert res.returncode == 3, res.stderr
    assert "numerics.cfl" in res.stderr and "Traceback" not in res.stderr


def test_readme_key_reference_is_generated_from_the_dataclasses():
    from pathlib import Path

    from shipsph.cli.keys import keys_markdown

    text = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    block = text.split("<!-- keys:begin -->\n", 1)[1].split("<!-- keys:end -->", 1)[0]
    assert block.strip() == keys_markdown().strip()


def _bad_inputs(tmp):
    """(argv, expected message fragment, exit code): every one a distinct user mistake."""
    def write(name, text):
        path = tmp / name
        path.write_text(text)
        return str(path)

    good_ckpt = tmp / "other" / "checkpoints"
    return [
        (["run", str(tmp / "missing.toml")], "case file not found", 2),
        (["run", write("syntax.toml", "case = 'dambreak2d'\n[numerics\n")], "TOML syntax error", 2),
        (["run", write("nocase.toml", "[run]\nt_end = 1.0\n")], "missing top-level key 'case'", 2),
        (["run", write("casetype.toml", "case = 3\n")], "expected a case name string", 2),
        (["run", write("typo.toml", "case = 'dambreak2d'\n[numerics]\ncfll = 1\n")], "Did you mean 'cfl'", 2),
        (["run", write("table.toml", "case = 'dambreak2d'\nnumerics = 3\n")], "expected a table of keys", 2),
        (["run", write("section.toml", "case = 'dambreak2d'\n[solver]\ncfl = 1\n")], "unknown section [solver]", 2),
        (["run", "dambrake2d"], "Did you mean 'dambreak2d'", 2),
        (["run", "dambreak2d", "--set", "numerics.cfl=fast"], "expected a number", 2),
        (["run", "dambreak2d", "--set", "geometry.a=-0.05"], "expected a value > 0.0 m", 2),
        (["run", "hydrostatic2d", "--set", "geometry.depth_over_dx=-20"], "expected a value >= 4", 2),
        (["run", "hydrostatic2d", "--set", "geometry.length=0.05"], "smaller than two particle spacings", 2),
        (["run", "dambreak2d", "--set", "geometry.column_height=0.01", "--set", "geometry.a_over_dx=4"],
         "holds no particles", 2),
        (["run", "hydrostatic2d", "--set", "geometry.wall_height=0.5"], "must be >= geometry.depth", 2),
        (["run", "dambreak2d", "--set", "geometry.column_height=4"], "exceeds geometry.wall_height", 2),
        (["run", "standingwave2d", "--set", "geometry.amplitude=0.4"], "well below the depth", 2),
        (["run", "dambreak2d", "--set", "run.output_format=xml"], "expected one of 'vtkhdf', 'vtu'", 2),
        (["run", "dambreak2d", "--set", "numerics.gamma=yes"], "expected true or false", 2),
        (["run", "dambreak2d", "--set", "run.t_end"], "expected section.key=value", 2),
        (["run", "dambreak2d", "--resume", str(tmp / "nothere.h5")], "checkpoint file not found", 2),
        (["run", "dambreak2d", "--resume", write("junk.h5", "not hdf5")], "unreadable checkpoint", 2),
        (["run", "dambreak2d", "--set", "geometry.a_over_dx=4", "--out", str(tmp / "mismatch"),
          "--resume", str(good_ckpt)], "different problem", 2),
    ]


def test_at_least_fifteen_bad_inputs_each_with_its_message_and_exit_code(tmp_path, capsys):
    from shipsph import cases
    from shipsph.cli.main import main
    from shipsph.io import list_checkpoints

    sim = cases.build("dambreak2d", ["geometry.a_over_dx=6", "run.t_end=0.01", "run.output_interval=0.01",
                                     "run.progress=false"])
    sim.run(tmp_path / "other")
    ckpt = list_checkpoints(tmp_path / "other" / "checkpoints")[-1]
    table = _bad_inputs(tmp_path)
    table[-1][0][-1] = str(ckpt)
    assert len({msg for _, msg, _ in table}) >= 15
    for argv, message, code in table:
        rc = main(argv)
        err = capsys.readouterr().err
        assert rc == code, (argv, err)
        assert message in err, (argv, err)
        lines = err.strip().splitlines()
        assert "Traceback" not in err and lines[-1].startswith("shipsph: error:"), (argv, err)
        assert sum(line.startswith("shipsph: error:") for line in lines) == 1, (argv, err)  # one paragraph


def test_guard_writes_the_offending_particles_and_the_last_good_state(tmp_path):
    from shipsph.io import read_checkpoint

    out = tmp_path / "bad"
    res = shipsph("run", "hydrostatic2d", "--set", "geometry.depth_over_dx=10", "--set", "numerics.cfl=20",
                  "--set", "numerics.c0_factor=2", "--set", "run.t_end=1.0", "--out", str(out))
    assert res.returncode == 3
    pts, fields, t_bad = read_vtkhdf(out / "failure" / "offending_particles.vtkhdf")
    assert pts.shape[0] >= 1 and fields["global_id"].size == pts.shape[0]
    assert str(fields["global_id"][0]) in res.stderr
    good_pts, good_fields, t_good = read_vtkhdf(out / "failure" / "last_good_state.vtkhdf")
    assert t_good < t_bad and np.all(np.isfinite(good_pts))
    arrays, attrs = read_checkpoint(out / "failure" / "last_good_state.h5")
    assert attrs["time"] == t_good and arrays["gid"].size == good_pts.shape[0]
    status = json.loads((out / "status.json").read_text())
    assert status["state"] == "failed" and "numerics.cfl" in status["message"]


def test_a_resolution_beyond_the_machine_is_refused_in_a_second_naming_the_key():
    """Before anything is allocated (it used to allocate until the out-of-memory killer came)."""
    import time

    for case, key in (("dambreak3d", "geometry.a_over_dx"), ("towing", "geometry.draft_over_dx"),
                      ("kelvin3d", "geometry.lambda_over_dx"), ("hydrostatic2d", "geometry.depth_over_dx")):
        t0 = time.process_time()
        res = shipsph("check", case, "--set", f"{key}=1000000000")
        assert res.returncode == 2, (case, res.stderr)
        assert "Traceback" not in res.stderr and f"{key} = 1000000000" in res.stderr, res.stderr
        assert "more than the" in res.stderr and "this machine has free" in res.stderr
        assert time.process_time() - t0 < 1.0  # the parent's CPU: the child is timed by its own answer


def test_check_at_a_resolution_the_machine_cannot_hold_answers_at_once(monkeypatch, capsys):
    """The reported defect: `check dambreak3d` at a/dx = 400 (1.3e8 particles) had not answered
    after 60 s. On a machine with 8 GiB free it now answers with the size and cost it estimates
    (cases/size.py) and says that a run would be refused (exit 2)."""
    import time

    from shipsph import memory
    from shipsph.cli.main import main

    monkeypatch.setattr(memory, "available_bytes", lambda: 8 << 30)
    t0 = time.perf_counter()
    assert main(["check", "dambreak3d", "--set", "geometry.a_over_dx=400"]) == 2
    assert time.perf_counter() - t0 < 5.0
    cap = capsys.readouterr()
    assert json.loads(cap.out)["particles"] == 128_000_000  # a column of 400 x 400 x 800 particles
    assert "1.28e+08 particles and 3.07e+07 wall elements need about 128 GiB, more than the 8 GiB" in cap.err, cap.err


def test_run_refuses_a_case_the_memory_cannot_hold_unless_forced(tmp_path, monkeypatch, capsys):
    from shipsph import memory
    from shipsph.cli.main import main

    monkeypatch.setattr(memory, "SMALL", 0)
    monkeypatch.setattr(memory, "available_bytes", lambda: 1000)  # a machine with 1000 bytes free
    args = ["run", "dambreak2d", "--set", "geometry.a_over_dx=6", "--set", "run.t_end=0.01",
            "--set", "run.progress=false", "--out", str(tmp_path / "a")]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "72 particles need about 72 KiB, more than the 1e+03 B this machine has free" in err, err
    assert "geometry.a_over_dx = 6" in err and "--force" in err
    assert not (tmp_path / "a").exists()
    assert main(args + ["--force"]) == 0
    assert (tmp_path / "a" / "diagnostics.csv").exists()
    with pytest.raises(memory.TooLarge, match="per rank"):  # ranks of a node share its memory
        memory.share_among(4)
        try:
            memory.require(10, 1000, "particles")
        finally:
            memory.share_among(1)


def test_doctor_checks_the_set_up_and_names_what_is_wrong(tmp_path):
    import os

    ok = shipsph("doctor", "--out", str(tmp_path / "out"))
    assert ok.returncode == 0, ok.stdout + ok.stderr
    for what in ("threads:", "numba cache:", "memory:", "MPI:", "disk:"):
        assert what in ok.stdout
    assert "2 ranks exchanged a message" in ok.stdout
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(blocker / "cache"))  # a folder inside a file: not writable
    bad = subprocess.run([sys.executable, "-m", "shipsph.cli.main", "doctor", "--out", str(tmp_path)],
                         capture_output=True, text=True, env=env)
    assert bad.returncode == 1 and "Traceback" not in bad.stderr
    assert f"error   numba cache: {blocker / 'cache'} is not writable" in bad.stdout
