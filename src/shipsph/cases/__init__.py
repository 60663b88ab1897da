"""Built-in cases: each is a geometry dataclass + build(config) -> Simulation, one registry.

    from shipsph import cases
    sim = cases.build("dambreak2d", overrides=["geometry.a_over_dx=40"])
    sim.run("out/db2d")
"""

from shipsph.cases.registry import build, default_config, list_cases, load_config, too_large

__all__ = ["build", "default_config", "list_cases", "load_config", "too_large"]
