"""The core API over the extension: the scene (``params``: :class:`Params`, eqs 1-6), the solver's settings
(``options``: :class:`SolverOptions`, the method choice ``auto``) and one run (``simulation``: :func:`simulate`,
:class:`Result`, :class:`Events`).

Imports only ``vibrodrill._support`` and ``vibrodrill._core``.
"""
