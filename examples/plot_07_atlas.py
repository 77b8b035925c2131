"""
The design atlas
================

Where in the plane of the mass ratio and the frequency ratio does the drill settle on a stable periodic
vibro-impact cycle, and how far is that from the paper's claimed box? The atlas colours each cell by its regime,
outlines the stable region, hatches the cells where the largest Lyapunov exponent is positive, and draws the box.
At the paper's gap (30 mm) no cell is stable; at gap 20 mm and ``v_cr`` 3 m/s a stable region appears.

Full size: ``vibrodrill atlas --set gap=0.02 --set v_cr=3 --out atlas`` (19 x 17 cells with the boundary
curves, a few minutes on 2 cores).
"""

import vibrodrill as vd

a = vd.atlas(vd.Params(gap=0.02, v_cr=3.0), axes={"beta": (0.1, 1.0), "frequency_ratio": (0.6, 1.0)},
             resolution=(7, 5), t_end=30.0, boundaries=False, progress=False)
print(a)
print({k: a.numbers[k] for k in ("stable_cells", "cells", "box_share_stable")})
fig = vd.plotting.plot_atlas(a)
