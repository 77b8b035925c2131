"""
Continuation through a fold
===========================

Pseudo-arclength continuation follows a periodic orbit in one parameter through the turning points where
natural continuation (one solve per value) loses it, and locates the bifurcations on the way. Here a period-1
slip-only cycle (an inelastic contact, ``c0 = 6e4 N s/m``, gap 10 mm) continued in the friction coefficient
``mu``: the branch folds back at ``mu = 0.7496`` (a multiplier at +1), stable on one side (solid) and unstable on
the other (dashed).

Full size: ``vibrodrill continue mu 0.72 0.8 --method arclength --set gap=0.01 --set c0=60000 --plot fold.png``
(the same computation, a few seconds).
"""

import vibrodrill as vd

slip = vd.Params(gap=0.01, c0=60000.0)
branch = vd.continue_orbit(slip, "mu", [0.72, 0.8], method="arclength", max_points=100)
print(branch)
for pt in branch.points:
    print(f"{pt.kind} at mu = {pt.value:.5f}")
ax = vd.plotting.plot_branch(branch)
ax.set_title("a slip-only cycle continued in mu, through its fold", fontsize=10)
