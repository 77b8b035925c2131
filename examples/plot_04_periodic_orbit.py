"""
A periodic orbit and its Floquet multipliers
============================================

Newton shooting on the Poincare map at the striker's first touch (``x2 = gap``) finds the periodic
vibro-impact orbit, and the variational equations with a saltation matrix at every switch give the map's
Jacobian, whose eigenvalues are the orbit's Floquet multipliers. Inside the unit circle: stable. One of them is
about 0 when the orbit sticks (sticking forgets the bit's velocity).

Full size: this is the full computation (under a second).
"""

import numpy as np

import vibrodrill as vd

p = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)
orb = vd.find_periodic_orbit(p)
print(orb)

plt = vd.plotting.pyplot()
fig, (ax_orbit, ax_mult) = plt.subplots(1, 2, figsize=(10, 4.2), constrained_layout=True)
r = vd.simulate(p, t_end=orb.period, y0=orb.state, t_eval=np.linspace(0.0, orb.period, 800))
ax_orbit.plot(1e3 * r.x1, r.bit_velocity, label="bit")
ax_orbit.plot(1e3 * r.x2, r.v2 + p.v, label="striker")
ax_orbit.set_xlabel("displacement relative to the drive [mm]")
ax_orbit.set_ylabel("absolute velocity [m/s]")
ax_orbit.set_title(f"one period, T = {orb.period:.4f} s", fontsize=10)
ax_orbit.legend(fontsize=8)
circle = np.exp(1j * np.linspace(0.0, 2.0 * np.pi, 200))
ax_mult.plot(circle.real, circle.imag, color="0.6", lw=1)
ax_mult.plot(orb.multipliers.real, orb.multipliers.imag, "o", color="tab:blue")
ax_mult.set_aspect("equal")
ax_mult.set_xlabel("Re")
ax_mult.set_ylabel("Im")
ax_mult.set_title("Floquet multipliers and the unit circle: " + ("stable" if orb.stable else "unstable"),
                  fontsize=10)
