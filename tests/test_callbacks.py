"""User callbacks on the run loop's schedules (Simulation.add_callback): the right steps and
times, the same calls after a restart, and a failing callback stops the run with a checkpoint."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from shipsph import cases
from shipsph.io import list_checkpoints, read_checkpoint
from shipsph.simulation import CallbackError

CASE = ["geometry.a_over_dx=6", "run.t_end=0.3", "run.output_interval=0.1", "run.snapshot_every=0",
        "run.progress=false"]
EVERY_STEPS, EVERY_TIME = 7, 0.013


def _recording(sim):
    """Register a step callback and a time callback; each records (step, time) of its calls,
    and the time callback the time of the step before (to check it fired on the first step
    that reached each multiple)."""
    calls = {"steps": [], "time": []}
    before = {"t": sim.model.time}

    def on_steps(s):
        calls["steps"].append((s.model.step_count, s.model.time))

    def on_time(s):
        calls["time"].append((s.model.step_count, s.model.time, before["t"]))

    def track(s):
        before["t"] = s.model.time

    sim.add_callback(on_steps, steps=EVERY_STEPS)
    sim.add_callback(on_time, time=EVERY_TIME)
    sim.add_callback(track, steps=1)  # registered last: runs after on_time within a step
    return calls


@pytest.fixture(scope="module")
def straight():
    sim = cases.build("dambreak2d", CASE)
    calls = _recording(sim)
    res = sim.run(None)
    return calls, res


def test_callbacks_run_on_their_steps_and_times(straight):
    calls, res = straight
    steps = [s for s, _ in calls["steps"]]
    assert steps == list(range(EVERY_STEPS, res.steps + 1, EVERY_STEPS))
    served = []
    for step, t, t_before in calls["time"]:
        k = math.floor(t / EVERY_TIME * (1 + 1e-12))  # the multiple this call serves
        assert t_before < k * EVERY_TIME * (1 - 1e-12) <= t, (step, t, t_before)
        served.append(k)
    assert served == list(range(1, int(0.3 / EVERY_TIME * (1 + 1e-12)) + 1))  # each multiple once, in order


def test_callbacks_go_on_after_a_restart_as_in_the_straight_run(straight, tmp_path):
    calls, res = straight
    half = res.steps // 2 + 3  # not a multiple of either schedule
    first = cases.build("dambreak2d", CASE + [f"run.max_steps={half}"])
    part1 = _recording(first)
    first.run(tmp_path)
    second = cases.build("dambreak2d", CASE)
    part2 = _recording(second)
    second.run(tmp_path, resume="auto")
    for key in ("steps", "time"):
        joined = part1[key] + part2[key]
        # the restored run gets the time of the step before from the checkpoint: compare (step, t)
        assert [c[:2] for c in joined] == [c[:2] for c in calls[key]], key


def test_a_callback_that_raises_stops_the_run_with_its_message_and_a_checkpoint(tmp_path):
    sim = cases.build("dambreak2d", CASE)

    def probe_that_fails(s):
        if s.model.step_count == 12:
            raise ValueError("the probe's file is missing")

    sim.add_callback(probe_that_fails, steps=4)
    with pytest.raises(CallbackError) as info:
        sim.run(tmp_path)
    msg = str(info.value)
    assert "probe_that_fails" in msg and "ValueError: the probe's file is missing" in msg and "step 12" in msg
    assert isinstance(info.value.__cause__, ValueError)
    ckpt = list_checkpoints(tmp_path / "checkpoints")[-1]
    assert ckpt.name == "checkpoint_000000012.h5" and str(ckpt) in msg
    _, attrs = read_checkpoint(ckpt)
    assert attrs["step"] == 12
    status = json.loads((tmp_path / "status.json").read_text())
    assert status["state"] == "failed" and "probe_that_fails" in status["message"]
    # fixed, the run continues from there to the straight run's end state, bit for bit
    resumed = cases.build("dambreak2d", CASE)
    resumed.run(tmp_path, resume="auto")
    ref = cases.build("dambreak2d", CASE)
    ref.run(tmp_path / "ref")
    a = read_checkpoint(list_checkpoints(tmp_path / "checkpoints")[-1])[0]["data"]
    b = read_checkpoint(list_checkpoints(tmp_path / "ref" / "checkpoints")[-1])[0]["data"]
    assert np.array_equal(a, b)


def test_add_callback_needs_one_schedule():
    sim = cases.build("dambreak2d", CASE)
    for kw in ({}, {"steps": 3, "time": 0.1}):
        with pytest.raises(ValueError, match="exactly one"):
            sim.add_callback(lambda s: None, **kw)
