"""
The design atlas
================

Where in the plane of the mass ratio and the frequency ratio does the drill settle on a stable periodic
vibro-impact cycle, and how far is that from the paper's claimed box? The atlas colours each cell by the regime
its launch from rest reaches, hatches the cells where a stable periodic vibro-impact orbit exists (the orbit
census of each cell), marks the cells where attractors coexist, draws the box, and maps the largest Lyapunov
exponent beside it. At the paper's gap (30 mm) the box holds no stable orbit, the nearest 0.15 away; at gap 20 mm
and ``v_cr`` 3 m/s the stable region reaches into the box's corner (docs/atlas.rst).

Full size: ``vibrodrill atlas --set gap=0.02 --set v_cr=3 --out atlas`` (19 x 17 cells with the boundary
curves; the committed 29 x 17 atlas of the paper's scene took 11 minutes on 2 cores, most of it the curves).
"""

import vibrodrill as vd

a = vd.atlas(vd.Params(gap=0.02, v_cr=3.0), axes={"beta": (0.1, 1.0), "frequency_ratio": (0.6, 1.0)},
             resolution=(7, 5), t_end=30.0, boundaries=False, progress=False)
print(a)
print({k: a.numbers[k] for k in ("stable_cells", "cells", "box_share_stable")})
fig = vd.plotting.plot_atlas(a)
