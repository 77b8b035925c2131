"""Bitwise regression: each method and formulation on the paper case gives the very same numbers, bit for bit.

The hashes are SHA-256 over the raw bytes of the sample times, states, event times, kinds and states and the final
state; any change to the arithmetic of the core, however small, changes them, so a refactoring that must change
no behaviour is checked by them. A deliberate change of numerics updates them in the same commit and says why.

The explicit pairs (dopri5, dopri5_variational, verner, and auto: verner at the default rtol 1e-8) take their
event states from a real step of the method (``reintegrate_events``); with it off they give the interpolated event
states of CVODE-style root finding, whose hashes are kept too.
"""

import hashlib

import numpy as np
import pytest

import vibrodrill as vd

CASES = {
    "bdf": dict(method="bdf"),
    "adams": dict(method="adams"),
    "dopri5": dict(method="dopri5"),
    "verner": dict(method="verner"),
    "auto": dict(method="auto"),
    "bdf_energy": dict(method="bdf", energy=True),
    "dopri5_variational": dict(method="dopri5", variational=True),
    "regularised": dict(method="bdf", friction="regularised", epsilon=1e-4),
    "sign": dict(method="dopri5", friction="sign", fixed_step=1e-4),
    "step_end": dict(method="dopri5", event_location="step_end"),
}

EXPECTED = {
    "adams/impact": "816187c7a687fb19d3656a06c933870eec741b441a010aa54eab7c5dbac868c3",
    "adams/no_impact": "9df0884b13f55c2977545c4a2d3ca54fa2e8bbe16a0a300e0a956de834ff6b1c",
    "auto/impact": "179b2cbaf4431868d3312008f3df61438e4919da098d1138c9fc0db7b36152b0",
    "auto/no_impact": "630cec0d79bf811c8f7a04ec18bedfa8c6f9753c10051b3c2008ff5015c259ac",
    "bdf/impact": "d83d4b7ddf06836132bb54be3ddb1877c5acf43f6a24beeb7c9e1a0269518eaa",
    "bdf/no_impact": "53319c7ac460a1fe9b4fa3c90a2ba1820b6ed25536f2d46c5510eed62d0fea5d",
    "bdf_energy/impact": "425304de4a8e41ea181d7d9c19d1ea07354748b90ec84770d99f8417404b5ca9",
    "bdf_energy/no_impact": "9001410a1a7e979b6117bc7612811e4a07ce8fc7b2cc874bf4b8698967c1b235",
    "dopri5/impact": "ff4d3ed1cf14b4bbca2e2126b31a2887bce551f7d300e6fddd8086c1fefd01b7",
    "dopri5/no_impact": "46db2cfcb2a1fc7fb7681d8b4de71fd504caf3e6f80cad41b8cd130071d10368",
    "dopri5_variational/impact": "36f1f156c2a77f486e8d2c74ab066eed6a3b45164c34c7f690d6c5d697631e3d",
    "dopri5_variational/no_impact": "af259134dd7de1b1ff152d0412fb533753c04b2458eda0f15a436a8a1d52cafe",
    "regularised/impact": "d83d4b7ddf06836132bb54be3ddb1877c5acf43f6a24beeb7c9e1a0269518eaa",
    "regularised/no_impact": "027ffd341cefa18264066ad890e882c1d55ae6095b348338d1b0c2989ce49ba7",
    "sign/impact": "cf6497575992d84a9c773e4fc986d8fa386dce0a86bef87a4667ead741ab7dc6",
    "sign/no_impact": "0ebcd02b92543bb999eb954107ff66845a98d14d72de3503f864b0fe3ebdf276",
    "step_end/impact": "d6eab832de3f061da4194d4613aed82d413ae35bb6c783affc223937bf8ef76f",
    "step_end/no_impact": "3641b28dfebe2af3bb0b0e6ef58f46691ae21d2f81f37ea4ec6f83decd557509",
    "verner/impact": "179b2cbaf4431868d3312008f3df61438e4919da098d1138c9fc0db7b36152b0",
    "verner/no_impact": "630cec0d79bf811c8f7a04ec18bedfa8c6f9753c10051b3c2008ff5015c259ac",
}


def run_hash(case: str, no_impact: bool = False) -> str:
    p = vd.Params(impact=not no_impact)
    r = vd.simulate(p, t_end=40.0, t_eval=np.linspace(0.0, 40.0, 4001), rtol=1e-8, **CASES[case])
    h = hashlib.sha256()
    for a in (r.t, r.y, r.events.t, r.events.state, r.y_end):
        h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    h.update("|".join(r.events.kind.tolist()).encode())
    if r.energy_end is not None:
        h.update(np.array(list(r.energy_end.values())).tobytes())
    if r.phi_end is not None:
        h.update(np.ascontiguousarray(r.phi_end).tobytes())
    return h.hexdigest()


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("impact", [True, False], ids=["impact", "no_impact"])
def test_each_method_on_the_paper_case_is_bitwise_unchanged(case, impact):
    key = f"{case}/{'impact' if impact else 'no_impact'}"
    assert run_hash(case, no_impact=not impact) == EXPECTED[key]


#: 0.2.0's hashes of the explicit pairs, which ``reintegrate_events=False`` (event states from ARKODE's dense output,
#: as before) must still give.
DENSE_OUTPUT_EVENTS = {
    "auto/impact": "4ee1804a80c67de6b4c98e61871f00616eba071457990adaee6d5e1fcde15a21",
    "auto/no_impact": "11f90b40692b8d75b23693de66cfbe23eea05c11af2613d8db331fcb25313ac4",
    "dopri5/impact": "0c7dc470ecfb69d26c41c3e20dd1b884e46369a9b28a3c5f0905889474403b77",
    "dopri5/no_impact": "e0f7a52de790c1a6fbb5170be623e7e4ddb058c948aeb9c7985a77b8f68546d6",
    "dopri5_variational/impact": "4b613cc8d10a1d6ca8d98e48bccf8232a5d048ce7eb117f48ef2f855ab3eaee5",
    "dopri5_variational/no_impact": "c4c0ebee05df34b1e0767e4190f9882791536b6deaa68cc4bb97bdf28b4c51b8",
    "verner/impact": "4ee1804a80c67de6b4c98e61871f00616eba071457990adaee6d5e1fcde15a21",
    "verner/no_impact": "11f90b40692b8d75b23693de66cfbe23eea05c11af2613d8db331fcb25313ac4",
}


@pytest.mark.parametrize("key", sorted(DENSE_OUTPUT_EVENTS))
def test_the_off_switch_of_the_event_reintegration_gives_the_earlier_numbers(key, monkeypatch):
    case, scene = key.split("/")
    monkeypatch.setitem(CASES, case, {**CASES[case], "reintegrate_events": False})
    assert run_hash(case, no_impact=scene == "no_impact") == DENSE_OUTPUT_EVENTS[key]
