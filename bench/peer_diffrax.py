"""The compiled peer: the drill's hybrid model (paper eqs 1-6) written with diffrax, one ``jax.jit`` loop.

What a user could write in an afternoon with a compiled right-hand side, to measure vibrodrill against (a
benchmark, not a test; ``bench/baselines.py --peer`` times it). The same model as ``cpp/src/model.cpp`` with the
switched friction of eq 3 and the normal-force reading of eq 4:

* the state ``y = (x1, x2, x1', x2')`` [m, m, m/s, m/s], the bit's absolute velocity ``u = x1' + v``;
* the bit modes stick (``x1' = -v`` held, ``x1'' = 0``), slip forward and slip backward, friction
  ``mu N shape(|u|)`` with ``shape(s) = 1 - s/v_cr + s^3/(3 v_cr^3)`` (eq 1) and ``N = m1 g + I`` (eq 4);
* the contact of eq 6, ``I = k0 (x2 - gap) + c0 x2'`` while touching;
* the guards of ``Model::guards`` (slip ends at ``u = 0``; stick ends at ``A = +-mu N``; contact starts at
  ``x2 = gap`` or when the formula turns compressive, ends when it turns tensile) and the choice at rest of
  ``Model::mode_at_rest`` (the force balance 1 us ahead).

One ``diffrax.diffeqsolve`` per smooth piece (Dormand-Prince 5(4), Tsit5 or Dormand-Prince 8(7), a PID controller), ended by one
``diffrax.Event`` on the minimum of the mode's guards, its root found by bisection (optimistix); the mode switch
and the restart are a ``lax.while_loop`` over the pieces. Everything, the loop included, is one compiled function
of the parameters, so an m2 sweep neither retraces nor recompiles, and ``jax.vmap`` batches it.

Needs the ``peer`` extra (``pip install ".[peer]"``: jax and diffrax), in a venv of its own (jax wants a newer
numpy than the project's venv may hold).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time
from dataclasses import dataclass
from typing import Any, Callable

# two XLA host devices for the sweep (read when jax starts; one run uses the first)
os.environ.setdefault("XLA_FLAGS", "--xla_force_host_platform_device_count=2")

import diffrax
import jax
import jax.numpy as jnp
import numpy as np
import optimistix as optx

jax.config.update("jax_enable_x64", True)

#: Bit modes (the core's BitMode order is not needed: codes local to the peer).
STICK, FORWARD, BACKWARD = 0, 1, 2
#: Event kinds, codes into vibrodrill's EVENT_KINDS order ("stick", "slip", "reversal", "contact_on",
#: "contact_off").
KINDS = ("stick", "slip", "reversal", "contact_on", "contact_off")
EV_STICK, EV_SLIP, EV_REVERSAL, EV_ON, EV_OFF = range(5)
#: The parameter vector's order (floats of ``vd.Params``).
FIELDS = ("m1", "m2", "k1", "k2", "c2", "v", "mu", "g", "v_cr", "gap", "k0", "c0")
REST_LOOKAHEAD = 1e-6  # [s], Model::mode_at_rest's look-ahead
EPS = 2.220446049250313e-16


def param_vector(p: Any) -> np.ndarray:
    """The float fields of a ``vd.Params`` in ``FIELDS`` order (SI units)."""
    if p.added_friction != "normal_force":
        raise ValueError(f"added_friction = {p.added_friction!r} is out of range: the peer has 'normal_force' only")
    return np.array([float(getattr(p, f)) for f in FIELDS])


def _unpack(q: jax.Array) -> dict[str, jax.Array]:
    return {f: q[i] for i, f in enumerate(FIELDS)}


def _shape(s: jax.Array, vcr: jax.Array) -> jax.Array:
    """eq 1's friction shape, 1 - s/v_cr + s^3/(3 v_cr^3)."""
    return 1.0 - s / vcr + s**3 / (3.0 * vcr**3)


def _forces(y: jax.Array, bit: jax.Array, touching: jax.Array, q: dict[str, jax.Array], impact: bool):
    """(contact formula, contact force, applied force A, threshold mu N, friction) in the mode (eqs 2-4, 6)."""
    formula = q["k0"] * (y[1] - q["gap"]) + q["c0"] * y[3] if impact else jnp.zeros(())
    contact = jnp.where(touching, formula, 0.0) if impact else jnp.zeros(())
    applied = -(q["k1"] + q["k2"]) * y[0] + q["k2"] * y[1]
    threshold = q["mu"] * (q["m1"] * q["g"] + contact)
    u = y[2] + q["v"]
    friction = jnp.where(bit == STICK, applied,
                         jnp.where(bit == FORWARD, threshold * _shape(u, q["v_cr"]),
                                   -threshold * _shape(-u, q["v_cr"])))
    return formula, contact, applied, threshold, friction


def _rhs(y: jax.Array, bit: jax.Array, touching: jax.Array, q: dict[str, jax.Array], impact: bool) -> jax.Array:
    """eq 2 in the mode: the stick holds x1' (x1'' = 0)."""
    _, contact, applied, _, friction = _forces(y, bit, touching, q, impact)
    a1 = jnp.where(bit == STICK, 0.0, (applied - friction) / q["m1"])
    a2 = (-q["c2"] * y[3] - q["k2"] * (y[1] - y[0]) - contact) / q["m2"]
    return jnp.stack([y[2], y[3], a1, a2])


def _guards(y: jax.Array, bit: jax.Array, touching: jax.Array, q: dict[str, jax.Array], impact: bool):
    """The four guards of ``Model::guards`` and their time derivatives: positive inside the mode."""
    f = _rhs(y, bit, touching, q, impact)
    formula, _, applied, threshold, _ = _forces(y, bit, touching, q, impact)
    dformula = q["k0"] * y[3] + q["c0"] * f[3] if impact else jnp.zeros(())
    dcontact = jnp.where(touching, dformula, 0.0)
    d_applied = -(q["k1"] + q["k2"]) * f[0] + q["k2"] * f[1]
    d_threshold = q["mu"] * dcontact
    u = y[2] + q["v"]
    g0 = jnp.where(bit == STICK, threshold - applied, jnp.where(bit == FORWARD, u, -u))
    dg0 = jnp.where(bit == STICK, d_threshold - d_applied, jnp.where(bit == FORWARD, f[2], -f[2]))
    g1 = jnp.where(bit == STICK, threshold + applied, 1.0)
    dg1 = jnp.where(bit == STICK, d_threshold + d_applied, 0.0)
    if impact:
        g2 = jnp.where(touching, formula, q["gap"] - y[1])
        g3 = jnp.where(touching, 1.0, -formula)
    else:
        g2 = g3 = jnp.ones(())
    return jnp.stack([g0, g1, g2, g3]), jnp.stack([dg0, dg1])


def _mode_at_rest(y: jax.Array, touching: jax.Array, q: dict[str, jax.Array], impact: bool) -> jax.Array:
    """``Model::mode_at_rest``: the force balance 1 us ahead picks stick, slip forward or slip backward."""
    g, dg = _guards(y, jnp.asarray(STICK), touching, q, impact)
    ahead0, ahead1 = g[0] + REST_LOOKAHEAD * dg[0], g[1] + REST_LOOKAHEAD * dg[1]
    _, _, _, threshold, _ = _forces(y, jnp.asarray(STICK), touching, q, impact)
    noise = 64 * EPS * (jnp.abs(threshold) + (q["k1"] + q["k2"]) * jnp.abs(y[0]) + q["k2"] * jnp.abs(y[1]))
    inside = (g[0] > noise) & (g[1] > noise)
    return jnp.where((ahead0 < 0) & (ahead0 <= ahead1), jnp.where(inside, STICK, FORWARD),
                     jnp.where(ahead1 < 0, jnp.where(inside, STICK, BACKWARD), STICK))


def _guard_scales(q: dict[str, jax.Array], bit: jax.Array, touching: jax.Array, impact: bool) -> jax.Array:
    """A scale for each guard (the static friction mu m1 g [N] for the forces, v [m/s] for the slip's velocity,
    1 mm for the gap), so that the root finder's one tolerance means the same for each."""
    force = q["mu"] * q["m1"] * q["g"]
    s0 = jnp.where(bit == STICK, force, q["v"])
    s2 = jnp.where(touching, force, 1e-3) if impact else jnp.ones(())
    return jnp.stack([s0, force, s2, force])


@dataclass(frozen=True)
class PeerRun:
    """What one peer run answers: the event log and its cost."""

    event_t: np.ndarray  # [s]
    event_kind: list[str]
    y_end: np.ndarray
    steps: int  # accepted steps
    rejected: int
    pieces: int
    overflow: bool  # more events than the log holds


def make_peer(impact: bool, t_end: float, rtol: float = 1e-8, atol: float = 1e-10, solver: str = "dopri5",
              max_events: int = 8192) -> Callable[[jax.Array], tuple[jax.Array, ...]]:
    """The compiled run from rest: a function of the parameter vector (``param_vector``) giving (event times,
    event kinds, number of events, final state, accepted steps, rejected steps, pieces, ok). ``impact`` and the
    tolerances are baked in; ``jax.jit`` of it is compiled at its first call."""
    stepper = {"dopri5": diffrax.Dopri5, "tsit5": diffrax.Tsit5, "dopri8": diffrax.Dopri8}[solver]()
    controller = diffrax.PIDController(rtol=rtol, atol=atol)
    # both the bracket [s] and the scaled guard must fall below atol (optimistix ends on both); under vmap the
    # finder also runs, masked, on points without an event, whose bracket holds no root: expand, not raise
    finder = optx.Bisection(rtol=1e-14, atol=1e-9, expand_if_necessary=True)

    def field(t: Any, y: jax.Array, args: tuple) -> jax.Array:
        bit, touching, qv = args
        return _rhs(y, bit, touching, _unpack(qv), impact)

    def cond(t: Any, y: jax.Array, args: tuple, **kwargs: Any) -> jax.Array:
        bit, touching, qv = args
        q = _unpack(qv)
        return jnp.min(_guards(y, bit, touching, q, impact)[0] / _guard_scales(q, bit, touching, impact))

    term = diffrax.ODETerm(field)
    event = diffrax.Event(cond, root_finder=finder, direction=False)

    def run(qv: jax.Array) -> tuple[jax.Array, ...]:
        q = _unpack(qv)
        y0 = jnp.zeros(4)
        touching0 = jnp.asarray(False)
        bit0 = jnp.where(y0[2] + q["v"] > 0, FORWARD, jnp.where(y0[2] + q["v"] < 0, BACKWARD,
                                                                _mode_at_rest(y0, touching0, q, impact)))
        state0 = (jnp.asarray(0.0), y0, bit0, touching0, jnp.asarray(0), jnp.full(max_events, jnp.nan),
                  jnp.zeros(max_events, dtype=jnp.int32), jnp.asarray(0), jnp.asarray(0), jnp.asarray(0),
                  jnp.asarray(True), jnp.asarray(0))

        def going(s: tuple) -> jax.Array:
            t, n, ok = s[0], s[4], s[10]
            return (t < t_end) & (n < max_events) & ok

        def piece(s: tuple) -> tuple:
            t, y, bit, touching, n, ev_t, ev_k, steps, rejected, pieces, ok, _ = s
            sol = diffrax.diffeqsolve(term, stepper, t, t_end, None, y, args=(bit, touching, qv),
                                      stepsize_controller=controller, event=event, max_steps=10**6,
                                      saveat=diffrax.SaveAt(t1=True), throw=False)
            t1, y1 = sol.ts[-1], sol.ys[-1]
            fired = sol.event_mask
            good = diffrax.is_okay(sol.result)
            g, _ = _guards(y1, bit, touching, q, impact)
            slot = jnp.argmin(g / _guard_scales(q, bit, touching, impact))
            # the bit's guards
            was_slip = bit != STICK
            y_rest = y1.at[2].set(-q["v"])  # u = 0: the bit rests on the surface
            at_rest = _mode_at_rest(y_rest, touching, q, impact)
            new_bit_bit = jnp.where(was_slip, at_rest, jnp.where(slot == 0, FORWARD, BACKWARD))
            kind_bit = jnp.where(was_slip, jnp.where(at_rest == STICK, EV_STICK, EV_REVERSAL), EV_SLIP)
            y_bit = jnp.where(was_slip & (at_rest == STICK), y_rest, y1)
            # the contact's guards: a stuck bit looks again at its balance under the new normal force
            new_touching = jnp.logical_not(touching)
            kind_contact = jnp.where(touching, EV_OFF, EV_ON)
            is_bit = slot < 2
            new_bit = jnp.where(is_bit, new_bit_bit, bit)
            new_touching = jnp.where(is_bit, touching, new_touching)
            kind = jnp.where(is_bit, kind_bit, kind_contact)
            y_next = jnp.where(is_bit, y_bit, y1)
            ev_t = jnp.where(fired, ev_t.at[n].set(t1), ev_t)
            ev_k = jnp.where(fired, ev_k.at[n].set(kind), ev_k)
            return (t1, y_next, jnp.where(fired, new_bit, bit), jnp.where(fired, new_touching, touching),
                    n + fired.astype(jnp.int32), ev_t, ev_k, steps + sol.stats["num_accepted_steps"],
                    rejected + sol.stats["num_rejected_steps"], pieces + 1, ok & good, sol.result._value)

        s = jax.lax.while_loop(going, piece, state0)
        return s[5], s[6], s[4], s[1], s[7], s[8], s[9], s[10], s[11]

    return run


def result(out: tuple[jax.Array, ...], max_events: int = 8192) -> PeerRun:
    """A ``PeerRun`` from the compiled function's output (raises RuntimeError for a failed solve)."""
    ev_t, ev_k, n, y_end, steps, rejected, pieces, ok, code = (np.asarray(a) for a in out)
    if not bool(ok):
        raise RuntimeError(f"the diffrax peer failed after {int(pieces)} pieces at an event count of {int(n)}: diffrax result {int(code)}, events {ev_t[:int(n)]} {ev_k[:int(n)]}")
    n = int(n)
    return PeerRun(event_t=ev_t[:n], event_kind=[KINDS[k] for k in ev_k[:n]], y_end=y_end, steps=int(steps),
                   rejected=int(rejected), pieces=int(pieces), overflow=n >= max_events)


def agreement(ref_t: np.ndarray, ref_kind: list[str], t: np.ndarray, kind: list[str],
              tol: float) -> tuple[int, int, float]:
    """(events agreeing from the start: same kind in order and time within ``tol`` [s]; reference's count; the
    largest time difference over those)."""
    k, worst = 0, 0.0
    for a, b, ta, tb in zip(ref_kind, kind, ref_t, t):
        if a != b or not math.isfinite(tb) or abs(ta - tb) > tol:
            break
        worst = max(worst, abs(ta - tb))
        k += 1
    return k, len(ref_kind), worst


# ---------------------------------------------------------------------------------------------------------------
# The check and the timing against vibrodrill (one process)

T_END = 60.0  # [s]
RTOL, ATOL = 1e-8, 1e-10  # vibrodrill's default atol (core/options.py)
#: [s]: ten times bench/baselines.py's bound, because at the same rtol the peer's event times are about 5 times
#: further from the reference than vibrodrill's (on the impact scene 1.4e-6 s against 2.5e-7 s at 26 s; it takes
#: 30 % fewer steps): the check is of the logic (kinds in order), the bound of the accuracy the rtol gives.
EVENT_TIME_TOL = 1e-5
REF = {"method": "dopri5", "rtol": 1e-14, "atol": 1e-16}  # the reference of bench/baselines.py
#: (params, end of the check window [s]): the whole run without impact; with impact the first 26 s (its motion is
#: irregular after the first contact at about 24 s: no two solutions at rtol 1e-8 stay together much longer).
SCENES: dict[str, tuple[dict[str, Any], float]] = {
    "no impact, v_cr = 3 m/s": ({"impact": False, "v_cr": 3.0}, T_END),
    "no impact (paper)": ({"impact": False}, T_END),
    "impact (paper)": ({}, 26.0),
}


def _wall(call: Callable[[], Any]) -> float:
    """Wall time [s] of one call."""
    t0 = time.perf_counter()
    call()
    return time.perf_counter() - t0


def check_events(vd: Any, p: Any, window: float, peer: PeerRun) -> str:
    """The peer's events against vibrodrill's tight reference (``REF``, as bench/baselines.py's) up to
    ``window``: the same kinds in order, times within EVENT_TIME_TOL. Raises SystemExit on a disagreement (a peer
    that disagrees is not timed)."""
    r = vd.simulate(p, t_end=T_END, t_eval=[], **REF)
    ref_t, ref_k = np.asarray(r.events.t), [str(k) for k in r.events.kind]
    keep = ref_t <= window
    n_ref = int(np.count_nonzero(keep))
    k, _, worst = agreement(ref_t[keep], [x for x, w in zip(ref_k, keep) if w], peer.event_t, peer.event_kind,
                            EVENT_TIME_TOL)
    n_peer = int(np.count_nonzero(peer.event_t <= window))
    own = vd.simulate(p, t_end=T_END, t_eval=[], rtol=RTOL, atol=ATOL, method="dopri5")
    _, _, own_worst = agreement(ref_t[keep], [x for x, w in zip(ref_k, keep) if w], np.asarray(own.events.t),
                                [str(x) for x in own.events.kind], EVENT_TIME_TOL)
    line = (f"{k} of {n_ref} events agree up to {window:g} s with vibrodrill's reference (dopri5 at rtol "
            f"{REF['rtol']:g}; kinds in order, times within {worst:.1e} s, vibrodrill's dopri5 at rtol {RTOL:g} within {own_worst:.1e} s; "
            f"the peer has {n_peer}, over the whole run {len(peer.event_t)} against {len(ref_t)})")
    if k != n_ref or n_peer != n_ref or peer.overflow:
        raise SystemExit(f"the diffrax peer disagrees with vibrodrill: {line}")
    return line


def single_runs(vd: Any, repeats: int, solver: str) -> list[dict[str, Any]]:
    """Per scene: the event check, then vibrodrill (dopri5 and auto) and the peer timed in rounds (wall time,
    median of ``repeats``), the peer's compile apart."""
    rows = []
    for name, (fields, window) in SCENES.items():
        p = vd.Params(**fields)
        q = jnp.asarray(param_vector(p))
        f = jax.jit(make_peer(p.impact, T_END, RTOL, ATOL, solver))
        t0 = time.perf_counter()
        compiled = f.lower(q).compile()
        compile_s = time.perf_counter() - t0
        peer = result(jax.block_until_ready(compiled(q)))
        line = check_events(vd, p, window, peer)
        print(f"== {name}: {line}", flush=True)
        runs: dict[str, Callable[[], Any]] = {
            "vibrodrill dopri5": lambda p=p: vd.simulate(p, t_end=T_END, t_eval=[], rtol=RTOL, atol=ATOL,
                                                         method="dopri5"),
            "vibrodrill auto": lambda p=p: vd.simulate(p, t_end=T_END, t_eval=[], rtol=RTOL, atol=ATOL),
            f"diffrax {solver}": lambda c=compiled, q=q: jax.block_until_ready(c(q)),
        }
        times: dict[str, list[float]] = {k: [] for k in runs}
        for _ in range(repeats):
            for k, call in runs.items():
                times[k].append(_wall(call))
        med = {k: statistics.median(v) for k, v in times.items()}
        auto = vd.simulate(p, t_end=T_END, t_eval=[], rtol=RTOL, atol=ATOL)
        dp = vd.simulate(p, t_end=T_END, t_eval=[], rtol=RTOL, atol=ATOL, method="dopri5")
        peer_s = med[f"diffrax {solver}"]
        row = {"scene": name, "check": line, "compile_s": compile_s, "peer_s": peer_s,
               "vd_dopri5_s": med["vibrodrill dopri5"], "vd_auto_s": med["vibrodrill auto"],
               "auto_method": auto.settings["method"], "vd_steps": int(dp.stats["steps"]),
               "vd_auto_steps": int(auto.stats["steps"]), "peer_steps": peer.steps, "peer_rejected": peer.rejected,
               "peer_events": len(peer.event_t)}
        print(f"   vibrodrill dopri5 {med['vibrodrill dopri5'] * 1e3:.1f} ms ({row['vd_steps']} steps), auto "
              f"({row['auto_method']}) {med['vibrodrill auto'] * 1e3:.1f} ms ({row['vd_auto_steps']} steps), diffrax "
              f"{solver} {peer_s * 1e3:.1f} ms ({peer.steps} steps + {peer.rejected} rejected), its compile "
              f"{compile_s:.1f} s; peer / vibrodrill: dopri5 {peer_s / med['vibrodrill dopri5']:.2f}, auto "
              f"{peer_s / med['vibrodrill auto']:.2f}", flush=True)
        rows.append(row)
    return rows


def sweep(vd: Any, points: int, repeats: int, solver: str) -> dict[str, Any]:
    """A ``points``-point m2 sweep (50-150 kg) of 60-s runs on the no-impact v_cr = 3 m/s scene: ``vd.sweep`` on
    2 workers against the peer as a loop over two XLA host devices and as one ``vmap`` per device (wall time,
    median of ``repeats``; the peer's compiles apart). Each peer point's event count is checked against the
    loop's."""
    fields, _ = SCENES["no impact, v_cr = 3 m/s"]
    p = vd.Params(**fields)
    m2 = np.linspace(50.0, 150.0, points)
    qs = np.stack([param_vector(p.replace(m2=float(m))) for m in m2])
    devices = jax.devices()[:2]
    nd = len(devices)
    one = jax.jit(make_peer(p.impact, T_END, RTOL, ATOL, solver))
    batched = jax.pmap(jax.vmap(make_peer(p.impact, T_END, RTOL, ATOL, solver)), devices=devices)
    placed = [jax.device_put(jnp.asarray(qs[i]), devices[i % nd]) for i in range(points)]
    shards = jnp.asarray(qs.reshape(nd, points // nd, -1))
    t0 = time.perf_counter()
    jax.block_until_ready([one(x) for x in placed[:nd]])
    compile_loop = time.perf_counter() - t0
    t0 = time.perf_counter()
    jax.block_until_ready(batched(shards))
    compile_vmap = time.perf_counter() - t0

    def loop() -> list[Any]:
        return jax.block_until_ready([one(x) for x in placed])

    def vmapped() -> Any:
        return jax.block_until_ready(batched(shards))

    def vd_sweep() -> Any:
        return vd.sweep(p, grid={"m2": m2}, t_end=T_END, workers=2, progress=False,
                        solver={"rtol": RTOL, "atol": ATOL})

    times: dict[str, list[float]] = {"vd.sweep": [], "loop": [], "vmap": []}
    for _ in range(repeats):
        times["vd.sweep"].append(_wall(vd_sweep))
        times["loop"].append(_wall(loop))
        times["vmap"].append(_wall(vmapped))
    n_loop = np.array([int(o[2]) for o in loop()])
    n_vmap = np.asarray(vmapped()[2]).reshape(-1)
    if not np.array_equal(n_loop, n_vmap):
        raise SystemExit("the peer's vmap and loop disagree on the event counts of the sweep")
    med = {k: statistics.median(v) for k, v in times.items()}
    out = {"points": points, "devices": nd, "compile_loop_s": compile_loop, "compile_vmap_s": compile_vmap,
           **{f"{k}_s": v for k, v in med.items()}}
    print(f"== sweep of {points} m2 points: vd.sweep (2 workers) {med['vd.sweep']:.2f} s, peer loop on {nd} devices "
          f"{med['loop']:.2f} s, peer vmap {med['vmap']:.2f} s (compiles {compile_loop:.1f} s, {compile_vmap:.1f} s); "
          f"peer / vd.sweep: loop {med['loop'] / med['vd.sweep']:.2f}, vmap {med['vmap'] / med['vd.sweep']:.2f}",
          flush=True)
    return out


def check_points(arg: str, n: int) -> None:
    """Refuse a sweep's point count that the two devices cannot share evenly (0: no sweep)."""
    if n < 0 or n % 2:
        raise ValueError(f"{arg} = {n} is out of range: must be an even count >= 0 (0: no sweep)")


def table_md(rows: list[dict[str, Any]], sw: dict[str, Any] | None, solver: str, repeats: int) -> str:
    """The markdown table of docs/performance.md (ratios: the peer's time over vibrodrill's, > 1: vibrodrill
    faster)."""
    out = [(f"Wall time, median of {repeats} rounds in one process, 60-s runs from rest, rtol {RTOL:g}, atol "
            f"{ATOL:g}, events only; load average {os.getloadavg()[0]:.1f} on a shared machine: ratios only."), "",
           (f"| scene | events agree | peer ({solver}) / vibrodrill dopri5 | peer / vibrodrill auto (method) | "
            "steps: vibrodrill dopri5 / peer (+ rejected) | peer's compile [s] |"), "|---|---|---|---|---|---|"]
    for r in rows:
        agree = r["check"].split(" (")[0]
        out.append(f"| {r['scene']} | {agree} | {r['peer_s'] / r['vd_dopri5_s']:.2f} | "
                   f"{r['peer_s'] / r['vd_auto_s']:.2f} ({r['auto_method']}) | {r['vd_steps']} / {r['peer_steps']} "
                   f"(+{r['peer_rejected']}) | {r['compile_s']:.1f} |")
    if sw:
        out += ["", (f"A {sw['points']}-point m2 sweep (50-150 kg, no impact, v_cr = 3 m/s): peer / `vd.sweep` on 2 "
                f"workers: {sw['loop_s'] / sw['vd.sweep_s']:.2f} as a loop over {sw['devices']} XLA host devices, "
                f"{sw['vmap_s'] / sw['vd.sweep_s']:.2f} as vmap (compiles {sw['compile_loop_s']:.1f} s and "
                f"{sw['compile_vmap_s']:.1f} s apart).")]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    import vibrodrill as vd

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3, help="timing rounds (median of)")
    ap.add_argument("--solver", choices=("dopri5", "tsit5", "dopri8"), default="dopri5")
    ap.add_argument("--sweep-points", type=int, default=200, help="0: no sweep")
    a = ap.parse_args(argv)
    if a.repeats < 1:
        raise ValueError(f"--repeats = {a.repeats} is out of range: must be >= 1")
    check_points("--sweep-points", a.sweep_points)
    rows = single_runs(vd, a.repeats, a.solver)
    sw = sweep(vd, a.sweep_points, a.repeats, a.solver) if a.sweep_points else None
    print()
    print(table_md(rows, sw, a.solver, a.repeats))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
