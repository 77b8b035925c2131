"""
A run and its phase portraits
=============================

The paper's case (section 4.2.1) from rest: the bit builds up to stick-slip and the striker starts hitting it
(eqs 1-6). :func:`vibrodrill.plotting.plot_run` draws the time history of the whole run, the last second of it,
and the phase portraits of bit and striker over the second half.

Full size: ``vibrodrill run --out results`` (60 s of motion, about 1 s on one core).
"""

import vibrodrill as vd

r = vd.simulate(vd.Params(), t_end=20.0)
print(r)
print(vd.summarize(r))
fig = vd.plotting.plot_run(r, title="paper case, 20 s from rest")
