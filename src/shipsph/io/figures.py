"""Figures with matplotlib (Agg), saved atomically as PNG with labelled axes and units:
particle views of a state, wave-elevation maps (top view), wave cuts with optional
reference data, time series of diagnostics, transverse cuts."""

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
    _save(fig, path)


def _save(fig, path) -> None:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)


def plot_elevation_map(xs, ys, eta, path, title: str = "", lines=(), mirror: bool = True) -> None:
    """Top view of eta(x, y) [m] as filled contours with a symmetric colour scale; ``lines``:
    (label, x (k,), y (k,)) curves drawn on top (e.g. the Kelvin wedge); ``mirror``: a half
    domain y >= 0 is shown with its mirror image."""
    xs, ys, eta = np.asarray(xs), np.asarray(ys), np.asarray(eta, dtype=float)
    if mirror and ys.min() >= 0.0:
        ys, eta = np.concatenate([-ys[::-1], ys]), np.concatenate([eta[:, ::-1], eta], axis=1)
    vmax = float(np.nanmax(np.abs(eta))) or 1.0
    aspect = np.ptp(ys) / max(np.ptp(xs), 1e-30)
    fig, ax = plt.subplots(figsize=(10, min(10 * aspect * 0.9 + 1.5, 12)))
    levels = np.linspace(-vmax, vmax, 21)
    cs = ax.contourf(xs, ys, eta.T, levels=levels, cmap="RdBu_r", extend="both")
    for label, lx, ly in lines:
        ax.plot(lx, ly, "k--", lw=1.0, label=label)
    if lines:
        ax.legend(loc="upper right", fontsize=8)
    ax.set_xlabel("x [m] (stream direction)")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    ax.set_title(title)
    fig.colorbar(cs, ax=ax, label="wave elevation eta [m]", shrink=0.8)
    _save(fig, path)


def plot_wave_cuts(cuts, path, title: str = "", reference=None, xlabel: str = "x [m]",
                   reference_label: str = "reference", ylabel: str = "eta [m]") -> None:
    """cuts: (label, x, eta, rms or None) longitudinal cuts, one panel each; reference:
    label -> (x, eta) data drawn on the panel of the same label (points, or a dashed line
    when it is as dense as the cut: a theory)."""
    fig, axes = plt.subplots(len(cuts), 1, figsize=(9, 2.6 * len(cuts) + 0.6), squeeze=False, sharex=True)
    for ax, (label, x, eta, rms) in zip(axes[:, 0], cuts):
        ax.plot(x, eta, "C0-", lw=1.2, label="shipsph")
        if rms is not None:
            ax.fill_between(x, eta - rms, eta + rms, color="C0", alpha=0.25, lw=0, label="RMS over the window")
        if reference and label in reference:
            rx, rz = reference[label]
            style = dict(color="k", ls="--", lw=1.0) if len(rx) >= len(x) else dict(color="k", marker="o", ms=3, ls="")
            ax.plot(rx, rz, label=reference_label, **style)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_ylabel(ylabel)
        ax.set_title(label, fontsize=10)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel(xlabel)
    fig.suptitle(title)
    fig.tight_layout()
    _save(fig, path)


def plot_time_series(table: dict, columns, path, title: str = "", units: dict | None = None) -> None:
    """One panel per column of ``table`` (name -> array; 'time' is the abscissa)."""
    units = units or {}
    columns = [c for c in columns if c in table]
    fig, axes = plt.subplots(len(columns), 1, figsize=(9, 1.9 * len(columns) + 0.8), squeeze=False, sharex=True)
    for ax, c in zip(axes[:, 0], columns):
        ax.plot(table["time"], table[c], "C0-", lw=1.0)
        ax.set_ylabel(f"{c} [{units.get(c, '-')}]", fontsize=8)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    _save(fig, path)


def plot_transverse_cut(y, z, value, path, label: str, title: str = "") -> None:
    """Particles of a slab x = const seen from downstream (y-z), coloured by ``value``."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    sc = ax.scatter(y, z, c=value, s=6, cmap="magma", linewidths=0)
    ax.set_xlabel("y [m]")
    ax.set_ylabel("z [m]")
    ax.set_aspect("equal")
    ax.set_title(title)
    fig.colorbar(sc, ax=ax, label=label)
    _save(fig, path)


def plot_breaking_snapshots(panels, path, title: str = "", xlim=None, ylim=None, spacing=None) -> None:
    """2D+t snapshots (seed Fig. 6): ``panels`` is a list of dicts with x, z (particles), surface
    (bool: free-surface particles), trackers (int: 0 none, 1 the top layer, 2 the next),
    wall (xs, zs) of the body's section, and a label; ``spacing``: the particle spacing in the
    plot's units, which sizes the dots (with xlim given)."""
    # each panel as tall as its equal-aspect axes need (a 3D cut is far taller than a 2D+t plane)
    aspect = (ylim[1] - ylim[0]) / (xlim[1] - xlim[0]) if xlim and ylim and None not in (*xlim, *ylim) else 0.17
    fig, axes = plt.subplots(len(panels), 1, figsize=(10, max(1.6, 9.0 * aspect + 0.9) * len(panels)), squeeze=False)
    dot = 0.4  # marker area [pt^2]; with a spacing, a dot of 40 % of it (120 dpi, 10 in over xlim)
    if spacing is not None and xlim and None not in xlim:
        dot = max(0.4, (0.4 * spacing / (xlim[1] - xlim[0]) * 10.0 * 72.0) ** 2)
    for ax, p in zip(axes[:, 0], panels):
        ax.scatter(p["x"], p["z"], s=dot, c="0.75", linewidths=0)
        s = p["surface"]
        ax.scatter(p["x"][s], p["z"][s], s=2 * dot, c="tab:blue", linewidths=0)
        for layer, colour in ((1, "tab:red"), (2, "tab:orange")):
            t = p["trackers"] == layer
            ax.scatter(p["x"][t], p["z"][t], s=2 * dot, c=colour, linewidths=0)
        ax.plot(*p["wall"], "k-", lw=1.5)
        ax.set_aspect("equal")
        if xlim is not None:
            ax.set_xlim(*xlim)
        if ylim is not None:
            ax.set_ylim(*ylim)
        ax.set_ylabel("z / H")
        ax.set_title(p["label"], fontsize=9)
    axes[-1, 0].set_xlabel("y / H")
    fig.suptitle(title)
    fig.tight_layout()
    _save(fig, path)
