"""Digitise the experimental wave profile on the Wigley hull at Fr = 0.313 from
../shared/validation-data/wigley-figures/Guanghua2013.png (2 g zeta / U^2 against 2x/L, bow at
2x/L = +1) into validation/data/wigley_fr0.313_hull_profile_digitised.csv.

    python validation/digitise_wigley_profile.py

How: the axes are calibrated on the figure's tick marks (x ticks -1, -0.5, 0, 0.5, 1 at pixel
columns 69, 178, 286, 394, 502; y ticks 0.6 ... -0.4 every 0.2 at rows 8, 62, 116, 170, 223,
277), the filled circles are found as the dark blobs that survive an erosion by a disk of
radius 2 px (the curves and the hollow triangles are 1-2 px wide and vanish), and each blob's
centroid is a point. Blobs under 15 px (line crossings) are dropped, and so is the one blob that
sits on the computed curve's minimum between two circles (2x/L = 0.444). Reading tolerance: about
+-0.005 in 2x/L and +-0.01 in 2 g zeta / U^2 (one pixel is 0.0046 and 0.0037). Which symbol is
the experiment is not printed in the file (its legend is cut off): the filled circles are taken
as the measurement, the hollow triangles and the line as the two computations
(../shared/validation-data/wigley-figures/SOURCE.md: one experimental set, two computed).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg
import numpy as np

HERE = Path(__file__).resolve().parent
FIGURE = HERE.parent.parent / "shared" / "validation-data" / "wigley-figures" / "Guanghua2013.png"
OUT = HERE / "data" / "wigley_fr0.313_hull_profile_digitised.csv"


def _blobs(mask: np.ndarray) -> list[np.ndarray]:
    pts = set(zip(*np.nonzero(mask)))
    found = []
    while pts:
        seed = pts.pop()
        stack, comp = [seed], [seed]
        while stack:
            y, x = stack.pop()
            for ny in (y - 1, y, y + 1):
                for nx in (x - 1, x, x + 1):
                    if (ny, nx) in pts:
                        pts.remove((ny, nx))
                        stack.append((ny, nx))
                        comp.append((ny, nx))
        found.append(np.array(comp, dtype=float))
    return found


def digitise() -> np.ndarray:
    im = mpimg.imread(FIGURE)
    dark = im[..., :3].mean(axis=-1) < 0.55
    eroded = np.ones_like(dark)
    for dy in range(-2, 3):
        for dx in range(-2, 3):
            if dx * dx + dy * dy <= 4:
                eroded &= np.roll(np.roll(dark, dy, 0), dx, 1)
    eroded[:, :75] = False  # the y axis and its labels
    eroded[272:, :] = False  # the x axis and below
    eroded[:5, :] = False
    points = []
    for comp in _blobs(eroded):
        if len(comp) < 15:
            continue
        row, col = comp.mean(axis=0)
        x, y = (col - 286.0) / 216.25, (170.0 - row) / 269.0
        if abs(x - 0.444) < 0.01:  # on the computed curve's minimum, between two circles
            continue
        points.append((x, y))
    return np.array(sorted(points))


def main() -> None:
    pts = digitise()
    x_over_l = 0.5 * (1.0 - pts[:, 0])  # from the bow
    eta = 0.5 * pts[:, 1]  # g zeta / U^2
    order = np.argsort(x_over_l)
    lines = ["# Wigley hull (L/B = 10, L/T = 16), Fr = 0.313, measured wave profile on the hull, digitised from",
             "# Guanghua2013.png by validation/digitise_wigley_profile.py (tolerance +-0.0025 in x/L, +-0.005 in eta g/U^2)",
             "x_over_L,eta_g_over_U2"]
    lines += [f"{a:.4f},{b:.4f}" for a, b in zip(x_over_l[order], eta[order])]
    OUT.parent.mkdir(exist_ok=True)
    OUT.write_text("\n".join(lines) + "\n")
    print(f"{len(order)} points -> {OUT}")


if __name__ == "__main__":
    main()
