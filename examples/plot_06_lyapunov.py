"""
A Lyapunov spectrum
===================

Benettin's method through the switches (the saltation matrices of the variational equations) on the periodic
orbit of the earlier examples: one exponent is 0 (along the flow), two are ``ln|mu|/T`` of the Floquet
multipliers, and the stick's collapsed direction goes to ``-inf`` (drawn as the lowest running value it had).

Full size: ``vd.lyapunov_exponents(p, 60.0, y0=orb.state, t_transient=0.0)`` (a few seconds).
"""

import numpy as np

import vibrodrill as vd

p = vd.Params(gap=0.02, v_cr=3.0).with_ratios(beta=0.6, frequency_ratio=0.75)
orb = vd.find_periodic_orbit(p)
spec = vd.lyapunov_exponents(p, 20.0, y0=orb.state, t_transient=0.0)
print("exponents [1/s]:", np.round(spec.exponents, 3))
print("ln|mu|/T [1/s]:", np.round(np.log(np.abs(orb.multipliers[:2])) / orb.period, 3))

plt = vd.plotting.pyplot()
fig, ax = plt.subplots(figsize=(8, 4), constrained_layout=True)
for k in range(3):
    ax.plot(spec.times, spec.trace[:, k], label=f"exponent {k + 1}: {spec.exponents[k]:.3f} 1/s")
ax.axhline(0.0, color="0.6", lw=0.8)
ax.set_xlabel("t [s]")
ax.set_ylabel("running exponent [1/s]")
ax.set_title("the fourth (the stick's direction) is -inf from the first stick on", fontsize=10)
ax.legend(fontsize=8)
