"""Property-based fuzzing of everything a user types or hands in (hypothesis).

The promise under test: a case file, a ``--set`` string or a mesh file, whatever its bytes,
either gives a valid configuration or mesh, or a user error (``ConfigError`` /
``GeometryError``, exit 2 from the CLI) whose message names the file or key. Never another
exception, never a traceback. A crash the fuzzer finds becomes a regular test below.

Only the parsing and validation layers are fuzzed here (milliseconds per example); the
examples that reach a build are the ones the regular tests cover.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import struct
import tempfile
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from shipsph.cases import default_config, list_cases, load_config  # noqa: E402
from shipsph.cases.hulls import HullShape, scaled_hull  # noqa: E402
from shipsph.cli.main import main  # noqa: E402
from shipsph.config import SECTIONS, ConfigError, apply_overrides  # noqa: E402
from shipsph.geometry import GeometryError  # noqa: E402
from shipsph.geometry.stl import read_mesh, write_stl  # noqa: E402
from shipsph.geometry.primitives import box_mesh  # noqa: E402

# CI: 150 examples per test from a fixed seed (derandomize); a longer search with
# SHIPSPH_FUZZ_EXAMPLES=5000 pytest tests/test_fuzz.py --hypothesis-show-statistics
FUZZ = settings(max_examples=int(os.environ.get("SHIPSPH_FUZZ_EXAMPLES", "150")), deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
CASES = sorted(list_cases())

# every key of every section of every case, and some that are not keys
_KEYS = sorted({(sec, f.name) for case in CASES for sec in SECTIONS
                for f in fields(getattr(default_config(case), sec))})
key_paths = st.one_of(
    st.sampled_from(_KEYS),
    st.tuples(st.sampled_from(SECTIONS + ("case", "Geometry", "")), st.text(max_size=12)),
)
toml_scalars = st.one_of(
    st.booleans(),
    st.integers(min_value=-(2**63), max_value=2**63 - 1),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
)
toml_values = st.recursive(toml_scalars, lambda inner: st.lists(inner, max_size=4), max_leaves=6)


def _toml_value(v) -> str:
    """A TOML literal for ``v`` (strings escaped as TOML basic strings)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    out = "".join(c if c.isprintable() and c not in '"\\' else f"\\u{ord(c):04x}" if ord(c) < 0x10000
                  else f"\\U{ord(c):08x}" for c in v)
    return f'"{out}"'


def _bare(key: str) -> str:
    return key if key and all(c.isalnum() or c in "_-" for c in key) and key.isascii() else _toml_value(key)


@st.composite
def toml_documents(draw) -> str:
    """A syntactically valid TOML case file: a case name (often a real one) and random
    sections, keys and values (often real ones)."""
    case = draw(st.one_of(st.sampled_from(CASES), st.text(max_size=10), st.integers()))
    lines = [f"case = {_toml_value(case) if not isinstance(case, str) else _toml_value(case)}"]
    sections: dict[str, dict] = {}
    for sec, key in draw(st.lists(key_paths, max_size=6)):
        sections.setdefault(sec, {})[key] = draw(toml_values)
    for sec, values in sections.items():
        lines.append(f"[{_bare(sec)}]")
        lines += [f"{_bare(k)} = {_toml_value(v)}" for k, v in values.items()]
    return "\n".join(lines) + "\n"


@contextlib.contextmanager
def _file(name: str, raw: bytes):
    """A temporary file ``name`` holding ``raw``."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / name
        path.write_bytes(raw)
        yield path


def _user_error_or_config(fn, *args):
    """Call ``fn``: a Config is fine, a ConfigError must say something; anything else fails."""
    try:
        return fn(*args)
    except ConfigError as exc:
        assert str(exc).strip(), "a ConfigError with an empty message"
        return None


def _cli_check(path: Path) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["check", str(path)])
    return code, err.getvalue()


@FUZZ
@given(st.binary(max_size=400))
def test_random_bytes_as_a_case_file_exit_2_naming_the_file(raw):
    with _file("case.toml", raw) as path:
        try:
            load_config(str(path))
        except ConfigError as exc:
            assert str(path) in str(exc)
        else:  # a random byte string that is a valid case file would be a miracle
            pytest.fail(f"random bytes {raw!r} accepted as a case file")


@FUZZ
@given(toml_documents())
def test_random_toml_documents_give_a_config_or_a_user_error(text):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "case.toml"
        path.write_text(text, encoding="utf-8")
        cfg = _user_error_or_config(load_config, str(path))
        if cfg is not None:  # what was accepted must read back as itself
            again = Path(tmp) / "again.toml"
            again.write_text(cfg.to_toml(), encoding="utf-8")
            assert load_config(str(again)) == cfg


@FUZZ
@given(st.sampled_from(CASES), key_paths, toml_values)
def test_random_keys_and_values_against_every_case_schema(case, path, value):
    sec, key = path
    cfg = default_config(case)
    got = _user_error_or_config(apply_overrides, cfg, [f"{sec}.{key}={_toml_value(value)}"])
    if got is not None and sec in SECTIONS:  # accepted: the key exists and holds a value of its type
        new = getattr(getattr(got, sec), key)
        assert type(new) is type(getattr(getattr(cfg, sec), key))
        if isinstance(new, float):
            assert math.isfinite(new)


@FUZZ
@given(st.lists(st.text(max_size=40), max_size=3))
def test_random_set_strings_give_a_config_or_a_user_error(texts):
    _user_error_or_config(apply_overrides, default_config("dambreak2d"), texts)


def _valid_stl(tmp: Path, binary: bool) -> bytes:
    path = tmp / "box.stl"
    write_stl(path, box_mesh([0.0, 0.0, 0.0], [1.0, 0.3, 0.2]), binary=binary)
    return path.read_bytes()


def _mesh_or_geometry_error(path: Path):
    """read_mesh and the hull checks: a mesh or a GeometryError/ConfigError naming the file."""
    try:
        read_mesh(path)
        return scaled_hull(HullShape(hull=str(path)), 0.01)
    except (GeometryError, ConfigError) as exc:
        assert str(path) in str(exc), f"the message does not name the file: {exc}"
        return None


@FUZZ
@given(st.binary(max_size=600))
def test_random_bytes_as_a_mesh_file_give_a_geometry_error(raw):
    with _file("hull.stl", raw) as path:
        _mesh_or_geometry_error(path)


@FUZZ
@given(st.booleans(), st.data())
def test_truncated_or_corrupted_stl_files_give_a_geometry_error(binary, data):
    with tempfile.TemporaryDirectory() as tmp:
        good = _valid_stl(Path(tmp), binary)
        raw = bytearray(good[: data.draw(st.integers(0, len(good)), label="cut")])
        for _ in range(data.draw(st.integers(0, 4), label="flips")):
            if raw:
                raw[data.draw(st.integers(0, len(raw) - 1))] = data.draw(st.integers(0, 255))
        path = Path(tmp) / "hull.stl"
        path.write_bytes(bytes(raw))
        _mesh_or_geometry_error(path)


@FUZZ
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32), min_size=9, max_size=9 * 6))
def test_binary_stl_with_any_coordinates_gives_a_mesh_or_a_geometry_error(coords):
    n = len(coords) // 9
    body = b"".join(struct.pack("<12fH", 0.0, 0.0, 0.0, *coords[9 * k: 9 * k + 9], 0) for k in range(n))
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "hull.stl"
        path.write_bytes(b"\0" * 80 + struct.pack("<I", n) + body)
        _mesh_or_geometry_error(path)


# -- crashes the fuzzer found, kept as regular tests -------------------------------------

def test_a_binary_file_saved_as_toml_is_a_user_error(tmp_path):
    path = tmp_path / "case.toml"
    path.write_bytes(bytes(range(256)))
    code, err = _cli_check(path)
    assert code == 2 and str(path) in err and "not a text case file" in err


def test_a_folder_named_like_a_case_file_is_a_user_error(tmp_path):
    path = tmp_path / "case.toml"
    path.mkdir()
    with pytest.raises(ConfigError, match="case file"):
        load_config(str(path))


def test_nan_vertices_are_refused_with_the_file_name(tmp_path):
    tri = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, np.nan, 0.0]], dtype="<f4")
    path = tmp_path / "nan.stl"
    path.write_bytes(b"\0" * 80 + struct.pack("<I", 1) + struct.pack("<12fH", 0, 0, 0, *tri.ravel(), 0))
    with pytest.raises(GeometryError, match="non-finite"):
        read_mesh(path)
