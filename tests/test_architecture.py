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
