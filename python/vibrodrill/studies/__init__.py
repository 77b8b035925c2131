"""Studies of the dynamics, each built on many runs: parameter sweeps (``sweep``), periodic orbits, their Floquet
multipliers and continuation (``orbits``), regime-boundary curves (``boundaries``), Lyapunov spectra
(``lyapunov``), basins of attraction (``basins``), the orbit census of a scene (``census``), the design atlas
(``atlas``) and the design search (``design``).

Imports only ``vibrodrill.analysis``, ``vibrodrill.core``, ``vibrodrill._support`` and ``vibrodrill._core``; the
entry points are re-exported at the package's top level (``vd.sweep``, ``vd.atlas``, ...).
"""
