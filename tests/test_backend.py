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
    assert "shipsph.gather.double._make_gradients.<locals>.gradients#1" in keys


def test_a_kernel_the_child_cannot_rebuild_compiles_in_process_with_a_warning(tmp_path):
    """A kernel defined in a script (module __main__) cannot be found by the compiling child:
    it still runs, compiled here, and the warning says why."""
    script = tmp_path / "probe.py"
    script.write_text(
        "import numpy as np\n"
        "from shipsph.backend import cpu\n"
        "@cpu.parallel\n"
        "def probe(a):\n"
        "    for i in cpu.prange(a.size):\n"
        "        a[i] += i\n"
        "a = np.zeros(5)\n"
        "probe(a)\n"
        "print(a.tolist())\n")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    res = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=env)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "[0.0, 1.0, 2.0, 3.0, 4.0]"
    assert "could not compile __main__.probe#0" in res.stderr and "The child said" in res.stderr, res.stderr


def test_the_cache_key_carries_the_package_source(monkeypatch):
    """numba keys a cached kernel by its own bytecode only; shipsph adds a hash of the whole
    package, so editing an inlined helper in another module (a kernel, the scan window) makes
    every kernel recompile instead of loading stale code."""
    import numpy as np

    from shipsph.neighbours import CellGrid, build_cell_list
    from shipsph.neighbours import count as count_module

    pos = np.zeros((3, 2))
    grid = CellGrid.covering([0, 0, 0], [1, 1, 1], 0.5, 3)
    _, cells = build_cell_list(grid, pos, np.arange(2, dtype=np.int64))
    count_module.count_neighbours(pos, cells, 0.5)  # compiled or loaded: now in the cache
    d = count_module._count.dispatcher
    sig = d.signatures[0]
    assert isinstance(d._cache, cpu.SourceAwareCache)
    assert cpu._in_cache(d, sig)
    assert d._cache._index_key(sig, d.targetctx.codegen())[2][-1] == cpu.source_hash()
    monkeypatch.setattr(cpu, "source_hash", lambda: "an edited package")
    assert not cpu._in_cache(d, sig)
