"""wormsym.derive.capsule: the capsule mode by mode in closed form, against the simulator.

The closed forms are SymPy's (``dsolve`` of each mode's linear ODE) with event times found
by mpmath at 30 digits: a second simulator, independent of :mod:`wormsym.simulate`. The
package's closed-form route (doubles) must agree with it to 1e-12.
"""

from __future__ import annotations

import dataclasses
from fractions import Fraction

import pytest

from wormsym.derive.capsule import capsule_modes
from wormsym.model.crawler import Actuator, load_model
from wormsym.simulate.crawler import simulate_model


def _closed(model, periods):
    b0, b1 = model.blocks
    spring = next(lk for lk in model.links if lk.kind == "spring")
    damper = next(lk for lk in model.links if lk.kind == "damper")
    return capsule_modes(
        (b0.mass, b1.mass), (b0.f_fw, b0.f_bw), (spring.stiffness, spring.rest_length),
        damper.damping, list(model.actuators[0].segments),
        (model.x0[0], model.x0[1], model.v0[0], model.v0[1]), periods=periods, dps=30,
    )  # fmt: skip


WEAK = ((Fraction(1), Fraction(-1)), (Fraction(3), Fraction(1, 3)))


@pytest.mark.slow
@pytest.mark.parametrize(
    "segments, kinds",
    [
        (None, {"slide+", "slide-"}),  # the built-in: the shell never holds
        # a weaker drive: the shell holds in every period
        (WEAK, {"slide+", "slide-", "hold"}),
    ],
)
def test_the_capsule_in_closed_form_is_the_closed_form_route(segments, kinds):
    model = load_model("capsule")
    if segments is not None:
        model = dataclasses.replace(model, actuators=(Actuator(segments),))
    cm = _closed(model, 2)
    assert {m[2] for m in cm.modes} == kinds
    (x, v) = simulate_model(model, periods=2, route="closed-form").history[-1].final_state
    want = [float(s) for s in cm.state]
    scale = max(1.0, *map(abs, want))
    for a, b in zip([*x, *v], want, strict=True):
        assert abs(a - b) <= 1e-12 * scale


@pytest.mark.slow
def test_the_capsule_in_closed_form_lies_in_the_verified_enclosures():
    """Two periods of the weaker drive (holds included): the closed form at 30 digits lies
    inside the verified route's enclosures at 25 digits (their radius plus 1e-25)."""
    flint = pytest.importorskip("flint", reason="the verified route needs python-flint")
    import mpmath

    model = dataclasses.replace(load_model("capsule"), actuators=(Actuator(WEAK),))
    cm = _closed(model, 2)
    run = simulate_model(model, periods=2, route="verified", digits=25)
    balls = run.history[-1].balls
    old = flint.ctx.prec
    flint.ctx.prec = 200
    try:
        for ball, want in zip([*balls.x1, *balls.v1], cm.state, strict=True):
            gap = ball - flint.arb(mpmath.nstr(want, 45))  # the closed form's value, exact
            worst = abs(float(gap.mid())) + float(gap.rad())  # |true - closed| at most
            assert worst <= 1e-25 * max(1.0, abs(float(want)))
    finally:
        flint.ctx.prec = old


@pytest.mark.slow
def test_the_driven_spring_pair_in_closed_form_lies_in_the_verified_enclosures():
    """``pair_modes`` on the built-in spring-pair (both blocks on friction, driven): two
    periods through holds of either block and both sliding, within 1e-25 of the verified
    route's enclosures."""
    flint = pytest.importorskip("flint", reason="the verified route needs python-flint")
    import mpmath

    from wormsym.derive.capsule import pair_modes

    m = load_model("spring-pair")
    spring = next(lk for lk in m.links if lk.kind == "spring")
    cm = pair_modes(
        tuple(b.mass for b in m.blocks), tuple((b.f_fw, b.f_bw) for b in m.blocks),
        (spring.stiffness, spring.rest_length), Fraction(0), list(m.actuators[0].segments),
        (m.x0[0], m.x0[1], m.v0[0], m.v0[1]), periods=2, dps=30,
    )  # fmt: skip
    assert {"hold/slide+", "slide+/hold", "slide+/slide+"} <= {k for _, _, k in cm.modes}
    balls = simulate_model(m, periods=2, route="verified", digits=25).history[-1].balls
    old = flint.ctx.prec
    flint.ctx.prec = 200
    try:
        for ball, want in zip([*balls.x1, *balls.v1], cm.state, strict=True):
            gap = ball - flint.arb(mpmath.nstr(want, 45))
            assert abs(float(gap.mid())) + float(gap.rad()) <= 1e-25 * max(1.0, abs(float(want)))
    finally:
        flint.ctx.prec = old
