"""
Basins of attraction
====================

Which attractor each initial state reaches: a grid over the striker's initial displacement and velocity, each
cell simulated and its tail read as a sweep point is, the cells grouped by regime, period and section point.
This scene of the atlas's stable region has one attractor, which every cell of the grid reaches.

Full size: ``vd.basins(p, axes, resolution=20, t_end=60.0)`` (400 runs, about 20 s on 2 cores).
"""

import vibrodrill as vd

p = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.3, frequency_ratio=0.6)
b = vd.basins(p, {"x2": (-0.05, 0.05), "x2'": (-2.0, 2.0)}, resolution=6, t_end=40.0, progress=False)
print(b)
ax = vd.plotting.plot_basins(b)
