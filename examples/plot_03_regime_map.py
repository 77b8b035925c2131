"""
A regime map
============

The regime of every cell of a grid of the mass ratio ``beta = m2/m1`` and the frequency ratio
``omega2/omega1``, with the paper's claimed band of the ratio (0.75-0.8, section 3.2.4) and of beta (0.25-0.4,
the conclusions; one definition, ``vibrodrill.analysis.grid.PAPER_BOX``, which the atlas uses too) drawn over it,
beta on the horizontal axis as in the atlas. ``sweep(...).to_xarray()`` gives the same table with the two ratios as
dimensions.

Full size: ``vibrodrill regime-map --n 20 20 --plot map.png`` (400 runs of 60 s, about 15 s on 2 cores).
"""

import numpy as np

import vibrodrill as vd
from vibrodrill.analysis.grid import PAPER_BOX

grid = {"beta": np.linspace(0.1, 1.0, 10), "frequency_ratio": np.linspace(0.6, 1.0, 9)}
res = vd.sweep(vd.Params(), grid=grid, t_end=30.0, progress=False)
ax = vd.plotting.plot_regime_map(res, "beta", "frequency_ratio", bands=PAPER_BOX)
