"""Figures with matplotlib (Agg): particle scatter plots of a state."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from shipsph.files import atomic_path  # noqa: E402


def plot_particles(model, path, title: str = "") -> None:
    """Side view (x-z) coloured by speed; in 3D a second panel shows the top view (x-y)."""
    st = model.store
    speed = np.sqrt(np.einsum("kn,kn->n", st.velocities, st.velocities))
    dim = model.scheme.dim
    fig, axes = plt.subplots(1, 2 if dim == 3 else 1, figsize=(12 if dim == 3 else 8, 4.5), squeeze=False)
    ax = axes[0, 0]
    order = np.argsort(st["y"]) if dim == 3 else slice(None)
    sc = ax.scatter(st["x"][order], st["z"][order], c=speed[order], s=2, cmap="viridis", linewidths=0)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_aspect("equal")
    ax.set_title("side view")
    if dim == 3:
        ax2 = axes[0, 1]
        top = np.argsort(st["z"])
        ax2.scatter(st["x"][top], st["y"][top], c=speed[top], s=2, cmap="viridis", linewidths=0)
        ax2.set_xlabel("x [m]")
        ax2.set_ylabel("y [m]")
        ax2.set_aspect("equal")
        ax2.set_title("top view")
    fig.colorbar(sc, ax=axes.ravel().tolist(), label="|u| [m/s]")
    fig.suptitle(title)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)
