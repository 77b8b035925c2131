"""
A bifurcation diagram
=====================

A sweep of the striker mass ``m2`` with both Poincare sections over the settled tail of each point: the bit
velocity at each impact (top) and the bit displacement at each stick end (bottom). A value where the motion is
periodic shows a few dots, an irregular one a vertical smear; the grey ticks mark points without impacts.

Full size: ``vibrodrill sweep m2 25 400 --n 400 --plot bifurcation.png --csv bifurcation.csv`` (400 runs of 60 s,
about 15 s on 2 cores).
"""

import numpy as np

import vibrodrill as vd

res = vd.sweep(vd.Params(), grid={"m2": np.linspace(25.0, 400.0, 60)}, t_end=30.0, progress=False)
print(res)
fig = vd.plotting.bifurcation_figure(res, "m2")
