"""The CPU backend: parallel kernels run code loaded from numba's cache, whether or not it was cold."""

from __future__ import annotations

import os
import subprocess
import sys

from helpers import same_outputs
from shipsph.backend import cpu

CASE = ["dambreak2d", "--set", "geometry.a_over_dx=8", "--set", "run.t_end=0.15",
        "--set", "run.output_interval=0.05"]


def _run(out, cache_dir):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache_dir))
    res = subprocess.run([sys.executable, "-m", "shipsph.cli.main", "run", *CASE, "--out", str(out)],
                         capture_output=True, text=True, env=env)
    assert res.returncode == 0, res.stderr
    assert "could not compile" not in res.stderr, res.stderr
    return res


def test_a_run_that_compiles_equals_a_run_that_loads_the_cache(tmp_path):
    """With fast-math reassociation a kernel compiled in-process rounds differently from the same
    kernel loaded from the cache (1e-12 in rho after 0.3 s before the fix); both runs must agree."""
    cache = tmp_path / "numba-cache"
    _run(tmp_path / "cold", cache)  # empty cache: every kernel compiled (by the child processes)
    assert any(cache.rglob("*.nbc"))
    _run(tmp_path / "warm", cache)  # every kernel loaded
    same_outputs(tmp_path / "cold", tmp_path / "warm")


def test_every_parallel_kernel_is_registered_under_a_key_its_module_recreates():
    import importlib

    for module in ("boundaries", "diagnostics", "geometry", "physics"):  # the modules with kernels
        importlib.import_module(f"shipsph.{module}")

    keys = list(cpu._REGISTRY)
    assert len(keys) >= 14 and len(set(keys)) == len(keys)
    for key, kernel in cpu._REGISTRY.items():
        assert key.startswith(kernel.__wrapped__.__module__ + ".")
    # the two compiled variants of a pass (closure constant) get distinct keys in creation order
    assert "shipsph.physics.passes._make_gradients.<locals>.gradients#1" in keys

