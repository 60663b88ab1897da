"""The case-file key reference, generated from the configuration dataclasses.

``python -m shipsph.cli.keys`` prints the Markdown that README.md embeds between the
``<!-- keys:begin -->`` / ``<!-- keys:end -->`` markers; a test checks they agree.
"""

from __future__ import annotations

from shipsph.cases import default_config, list_cases
from shipsph.config import NumericsConfig, RunConfig, StartupConfig, describe


def _table(header: str, cls) -> list[str]:
    lines = [header, "", "| key | default | unit | meaning |", "|---|---|---|---|"]
    for key, default, unit, doc in describe(cls):
        lines.append(f"| `{key}` | `{default}` | {unit} | {doc} |")
    return lines + [""]


def keys_markdown() -> str:
    out = []
    for title, cls in (("numerics", NumericsConfig), ("startup", StartupConfig), ("run", RunConfig)):
        out += _table(f"**[{title}]**", cls)
    seen = set()
    for name in list_cases():
        cls = type(default_config(name).geometry)
        if cls in seen:
            continue
        seen.add(cls)
        users = [n for n in list_cases() if type(default_config(n).geometry) is cls]
        out += _table(f"**[geometry]** of {', '.join(users)}", cls)
    return "\n".join(out)


if __name__ == "__main__":
    print(keys_markdown())
