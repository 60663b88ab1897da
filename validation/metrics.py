"""Evaluation of validation runs: the same functions serve the CI tests and the reports."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

G = 9.81


def _col(rows, name):
    return np.array([r[name] for r in rows], dtype=float)


def hydrostatic_metrics(rows, depth: float, dx: float) -> dict:
    """max|u|/sqrt(gH) after 3 sqrt(H/g); pressure errors (instantaneous at the end and of the
    time-mean over the last 3 sqrt(H/g)); free-surface offset; penetrations."""
    T = math.sqrt(depth / G)
    t = _col(rows, "time")
    late = t >= 3 * T
    tail = t >= t[-1] - 3 * T
    umax = _col(rows, "max_u") / math.sqrt(G * depth)
    return {
        "max_u_after_3T": float(umax[late].max()),
        "p_err_rms_end": float(rows[-1]["p_err_rms"]),
        "p_err_max_end": float(rows[-1]["p_err_max"]),
        "p_err_rms_mean_last_3T": float(_col(rows, "p_err_rms")[tail].mean()),
        "p_err_max_mean_last_3T": float(_col(rows, "p_err_max")[tail].mean()),
        "surface_offset_over_dx_max": float(np.max(np.abs(_col(rows, "surface_z")[late] - depth)) / dx),
        "penetrations_max": int(_col(rows, "inside_walls").max()),
        "clamp_events": int(rows[-1]["clamp_events"]),
        "e_kin_end_over_rho_g_H3": float(rows[-1]["e_kin"] / (1000.0 * G * depth**3)),
    }


def read_martin_moyce(data_dir: Path):
    path = Path(data_dir) / "dam-break" / "martin_moyce_1952_n2_2_a2.25in.csv"
    lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")][1:]
    return np.array([[float(v) for v in ln.split(",")] for ln in lines])


def dam_break_front_errors(rows, a: float, data_dir: Path) -> dict:
    """Relative front error |Z_sph - Z_exp| / Z_exp at the experimental times 1 <= T <= 3."""
    T = _col(rows, "time") * math.sqrt(2 * G / a)
    Z = _col(rows, "front_x") / a
    exp = read_martin_moyce(data_dir)
    sel = (exp[:, 0] >= 1.0) & (exp[:, 0] <= 3.0)
    z_sph = np.interp(exp[sel, 0], T, Z)
    rel = (z_sph - exp[sel, 1]) / exp[sel, 1]
    return {
        "T_exp": exp[sel, 0].tolist(), "Z_exp": exp[sel, 1].tolist(), "Z_sph": z_sph.tolist(),
        "rel_error": rel.tolist(), "max_abs_rel_error": float(np.abs(rel).max()),
        "penetrations_max": int(_col(rows, "inside_walls").max()),
        "clamp_events": int(rows[-1]["clamp_events"]),
        "T": T.tolist(), "Z": Z.tolist(),
    }


def _zero_crossings(t, s):
    s = s - s.mean()
    idx = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
    return t[idx] - s[idx] * (t[idx + 1] - t[idx]) / (s[idx + 1] - s[idx])


def standing_wave_metrics(rows, L: float, H: float, nu: float) -> dict:
    """Period from the upward zero crossings of the centre-of-mass x (it oscillates with the
    mode), energy decay rate from the kinetic-energy maxima, against linear theory."""
    k = math.pi / L
    omega = math.sqrt(G * k * math.tanh(k * H))
    period = 2 * math.pi / omega
    t = _col(rows, "time")
    xcm = _col(rows, "x_cm")
    up = _zero_crossings(t, xcm)
    measured = float(np.mean(np.diff(up))) if up.size >= 2 else float("nan")
    ek = _col(rows, "e_kin")
    peaks = [i for i in range(1, len(ek) - 1) if ek[i] >= ek[i - 1] and ek[i] > ek[i + 1]]
    peaks = [i for i in peaks if t[i] > 0.1 * period]
    rate = float(-np.polyfit(t[peaks], np.log(ek[peaks]), 1)[0]) if len(peaks) >= 2 else float("nan")
    return {
        "period_theory": period, "period_sph": measured, "period_rel_error": measured / period - 1.0,
        "energy_decay_rate_sph": rate, "energy_decay_rate_theory_4nuk2": 4 * nu * k * k,
        "decay_ratio": rate / (4 * nu * k * k), "n_periods": len(up),
        "eta_left_max": float(np.nanmax(np.abs(_col(rows, "eta_left")))),
    }
