"""How many fluid-image pairs cross a half hull (METHOD 2.4 R3, fluid part): the targets a blocking
specialisation of the passes would recompute. Usage: python validation/thin_hull_pairs.py T_OVER_DX"""

import sys, numpy as np
from shipsph.cases import build
from shipsph.geometry import winding_number
from shipsph.particles import GHOST, FLUID
tdx = int(sys.argv[1])
sim = build("hullstatic", [f"geometry.draft_over_dx={tdx}", "startup.pack_iterations=0", "run.progress=false"])
m = sim.model; m.prepare()
st = m.store; R = m.kernel.radius
pos = st.positions
hull = sim.hull
lo, hi = hull.bounds
fl = np.flatnonzero((st.kinds == FLUID) & (pos[1] < R) & (pos[0] > lo[0] - R) & (pos[0] < hi[0] + R) & (pos[2] > lo[2] - R))
gh = np.flatnonzero((st.kinds == GHOST) & (pos[0] > lo[0] - R) & (pos[0] < hi[0] + R) & (pos[2] > lo[2] - R))
# profile raster at y = 0
h = m.options.dx / 4
xs = np.arange(lo[0] - h, hi[0] + h, h); zs = np.arange(lo[2] - h, hi[2] + h, h)
X, Z = np.meshgrid(xs, zs, indexing="ij")
mask = (winding_number(np.stack([X.ravel(), np.zeros(X.size), Z.ravel()], 1), hull) > 0.5).reshape(X.shape)
P, G = pos[:, fl], pos[:, gh]
flagged = 0; blocked = 0; pairs = 0
for k in range(P.shape[1]):
    d = G - P[:, k:k+1]
    near = np.einsum("kn,kn->n", d, d) < R * R
    if not near.any(): continue
    g = G[:, near]; pairs += near.sum()
    t = P[1, k] / (P[1, k] - g[1])
    xc = P[0, k] + t * (g[0] - P[0, k]); zc = P[2, k] + t * (g[2] - P[2, k])
    ix = np.clip(((xc - xs[0]) / h).astype(int), 0, xs.size - 1); iz = np.clip(((zc - zs[0]) / h).astype(int), 0, zs.size - 1)
    b = mask[ix, iz].sum()
    if b: flagged += 1; blocked += b
n_fluid = int((st.kinds == FLUID).sum())
print(f"T/dx={tdx}: fluid {n_fluid}, near-plane targets {fl.size}, with ghost pairs {pairs} pairs; flagged targets {flagged} ({100*flagged/n_fluid:.1f} % of the fluid), blocked pairs {blocked}")
m.drop_ghosts()
