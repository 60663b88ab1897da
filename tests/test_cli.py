"""The command line: run writes the documented outputs; mistakes exit non-zero without a traceback."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import numpy as np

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
