"""The import-layer contract of ARCHITECTURE.md section 2 (checked by import-linter), and the
run loop's size."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_import_contracts_hold():
    exe = shutil.which("lint-imports") or str(Path(sys.executable).with_name("lint-imports"))
    res = subprocess.run([exe], cwd=ROOT, capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "0 broken" in res.stdout


def test_no_function_in_the_run_loop_is_longer_than_60_lines():
    """simulation/ stays a loop plus schedules, writers and guards (issue 20): a function
    that grows past 60 lines is a sign that something should be an action of its own."""
    import ast

    long = []
    for path in sorted((ROOT / "src" / "shipsph" / "simulation").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                lines = node.end_lineno - node.lineno + 1
                if lines > 60:
                    long.append(f"{path.name}:{node.lineno} {node.name} ({lines} lines)")
    assert not long, long


def test_physics_holds_no_loop_over_particles_or_pairs():
    """One physics source for every loop driver (issue 15): physics/ writes the equations as
    device functions and numpy expressions; the compiled loops (prange, @parallel, @serial) are
    shipsph.gather's and the other drivers'. A GPU driver reuses the same bodies."""
    import ast

    found = []
    for path in sorted((ROOT / "src" / "shipsph" / "physics").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Name) and node.id in ("prange", "parallel", "serial"):
                found.append(f"{path.name}:{node.lineno} {node.id}")
            if isinstance(node, ast.alias) and node.name in ("prange", "parallel", "serial"):
                found.append(f"{path.name}:{node.lineno} imports {node.name}")
    assert not found, found
    pairs = (ROOT / "src" / "shipsph" / "physics" / "pairs.py").read_text()
    for driver in ("double.py", "mixed.py"):  # both loops call the one pair source
        src = (ROOT / "src" / "shipsph" / "gather" / driver).read_text()
        assert "gradient_terms(" in src and "rate_terms(" in src, driver
    assert "def gradient_terms" in pairs and "def rate_terms" in pairs
