"""JSON Schemas (draft 2020-12) of what each verb's ``--json`` prints.

``wormsym VERB --json-schema`` prints :func:`schema` of ``VERB`` and exits 0, without
needing the verb's other options. Every key has its type and a one-line
``description`` (units where they apply, what ``null`` means, the paper's label where the
key is a paper formula); every key printed is ``required`` and the objects whose key set
is fixed have ``additionalProperties: false``. ``simulate`` and ``optimize`` print one
of two objects (the two-block worm, or a ``--model`` crawler): their schemas are a
``oneOf`` of both, told apart by the key ``model`` (present only with ``--model``).

One source of truth: ``evaluate``'s keys are the formulas of the catalogue, described by
the generated ``DOCS`` and ``LABELS`` of
:mod:`wormsym.numeric.formulas` (what ``wormsym export`` writes from
:mod:`wormsym.export.catalog`), not by a second copy here. This module imports nothing
heavy at import time (``wormsym.app.optimize_verb`` reads :data:`GAP` from it while the
parser is built); each schema function imports what it needs.
"""

from __future__ import annotations

import json
from typing import Any

from wormsym.design import KINDS
from wormsym.model.labels import NEED_ATTAINABLE_L, NO_GAIT
from wormsym.model.params import COSTS, EXCURSIONS, OBJECTIVES, ROUTE_WORDS, ROUTES

#: the JSON Schema dialect of every schema here
DIALECT = "https://json-schema.org/draft/2020-12/schema"

#: what ``gap`` of ``wormsym optimize --json`` means (also in ``wormsym optimize --help``)
GAP = (
    "relative gap between the gait's value and the proved bound, clipped at 0: energy "
    "(value - bound) / bound, speed (bound - value) / bound (dimensionless; 0.05 = within "
    "5 % of the bound); status is 'optimal' exactly where gap <= 1e-9"
)

#: the units every dimensional key is in (the inputs' units; unit masses)
UNITS = (
    "Units: those of the inputs, with unit masses: time as T, distance as L, force as f_bw "
    "(per unit mass: distance/time^2), velocity distance/time, work and energy "
    "force x distance."
)


# -- building blocks -----------------------------------------------------------------------
def _typed(kind: str | list[str], description: str, **more: Any) -> dict[str, Any]:
    return {"type": kind, "description": description, **more}


def _num(description: str, **more: Any) -> dict[str, Any]:
    return _typed("number", description, **more)


def _int(description: str, **more: Any) -> dict[str, Any]:
    return _typed("integer", description, **more)


def _str(description: str, **more: Any) -> dict[str, Any]:
    return _typed("string", description, **more)


def _bool(description: str) -> dict[str, Any]:
    return _typed("boolean", description)


def _or_null(s: dict[str, Any], null_means: str) -> dict[str, Any]:
    """``s`` or ``null``; the description says what ``null`` means."""
    kind = s["type"] if isinstance(s["type"], list) else [s["type"]]
    out = dict(s, type=[*kind, "null"], description=f"{s['description']}; null: {null_means}")
    if "enum" in out:
        out["enum"] = [*out["enum"], None]
    return out


def _array(items: dict[str, Any], description: str, **more: Any) -> dict[str, Any]:
    return {"type": "array", "description": description, "items": items, **more}


def _pair(description: str, first: dict[str, Any], second: dict[str, Any]) -> dict[str, Any]:
    """A JSON array of exactly two items."""
    return {
        "type": "array",
        "description": description,
        "prefixItems": [first, second],
        "items": False,
        "minItems": 2,
    }


def _object(description: str, properties: dict[str, dict[str, Any]], **more: Any) -> dict[str, Any]:
    """A fixed set of keys, all required, no others."""
    return {
        "type": "object",
        "description": description,
        "properties": properties,
        "required": list(properties),
        "additionalProperties": False,
        **more,
    }


def _document(verb: str, body: dict[str, Any], title: str | None = None) -> dict[str, Any]:
    return {
        "$schema": DIALECT,
        "title": title or f"wormsym {verb} --json",
        **body,
    }


# -- the verbs -----------------------------------------------------------------------------
def evaluate_schema() -> dict[str, Any]:
    """``wormsym evaluate --json``: every formula of the catalogue, ``L_attainable``, warnings.

    The descriptions are the catalogue's (the generated :mod:`wormsym.numeric.formulas`).

    Returns
    -------
    dict
        The JSON Schema.
    """
    from wormsym.numeric.formulas import ARGS, DOCS, LABELS

    props: dict[str, dict[str, Any]] = {}
    for name in ARGS:
        text = f"{DOCS[name]} (paper: {LABELS[name]})"
        if name in NEED_ATTAINABLE_L:
            text += f"; where L_attainable is false, {NO_GAIT}"
        props[name] = _num(text)
    props["L_attainable"] = _bool(
        "E_min <= L <= E_max: E(T) = L can be met (eqn_excursion_compute_final_L)"
    )
    props["warnings"] = _array(
        _str("one warning"),
        "the warnings also printed on stderr (an unattainable L); empty if none",
    )
    values = _object(
        "Every derived quantity at one gait point (the float route's values are within "
        f"the error bound TOL of the exact ones; --exact: exact, printed as floats). {UNITS}",
        props,
    )
    return _document(
        "evaluate",
        {
            "description": "One of two objects: every derived quantity (no key ranges), or "
            "with --ranges each free parameter's admissible interval (the key ranges).",
            "oneOf": [values, _evaluate_ranges()],
        },
    )


def _evaluate_ranges() -> dict[str, Any]:
    """``wormsym evaluate --ranges --json``: each free parameter's interval, the violations."""
    from wormsym.numeric.validate import FREE

    one = _object(
        "the admissible interval of one parameter with every other at its value (exact; "
        "the bounds are rational in the inputs)",
        {
            "value": _num("the parameter's given value"),
            "lo": _num("lower end of the interval (the exact value rounded once)"),
            "hi": _num("upper end of the interval (the exact value rounded once)"),
            "lo_open": _bool("the lower end is excluded"),
            "hi_open": _bool("the upper end is excluded"),
            "lo_exact": _str("the lower end as an exact rational, 'p/q' or 'p'"),
            "hi_exact": _str("the upper end as an exact rational, 'p/q' or 'p'"),
            "lo_bound": _or_null(
                _str("the formula of the lower end (a key of evaluate --json)"), "the end is 0"
            ),
            "hi_bound": _str("the formula of the upper end (a key of evaluate --json)"),
            "label": _str("the paper's label of the condition"),
            "given": _array(
                _str("a parameter"), "the other free parameters the interval depends on"
            ),
            "inside": _bool("the given value lies in the interval (for L: E(T) = L is attainable)"),
            "empty": _bool("no value is admissible with the others at their values"),
            "assumes": _array(
                _str("a parameter"),
                "those of given that are outside their own intervals (the interval is then "
                "one of an infeasible point)",
            ),
        },
    )
    return _object(
        "--ranges: the admissible interval of each free parameter (STEP 4; L: [E_min, "
        "E_max], eqn_excursion_compute_final_L), each with the others at their values",
        {
            "ranges": _object(
                "one interval per free parameter",
                {k: dict(one, description=f"the interval of {k}") for k in FREE},
            ),
            "violations": _array(
                _str("one violated condition, its paper label, value and interval"),
                "every violated condition of STEP 4 (empty: the point is feasible)",
            ),
            "feasible": _bool("no condition of STEP 4 is violated"),
        },
    )


def _two_block_simulation() -> dict[str, Any]:

    interval = {
        "start": _num("start of the interval (time, t1 = 0)"),
        "end": _num("end of the interval (time)"),
    }
    mode = _object(
        "one run of the same case of TABLE I",
        {
            "case": _or_null(
                _int("the case of TABLE I, 1-8", minimum=1, maximum=8),
                "a block sticks off a friction threshold (no case)",
            ),
            "regime": _str(
                "block 1 then block 2: + sliding forward, - backward, 0 stuck (e.g. '+0')",
                pattern="^[-+0]{2}$",
            ),
            **interval,
        },
    )
    force = _object(
        "one piece of the force on [0, T/2) (f(t + T/2) = -f(t))",
        {**interval, "F": _num("F = |f| on the piece (force)")},
    )
    props: dict[str, dict[str, Any]] = {
        "E": _num("excursion E(T) = max d - min d over the period, simulated (distance)"),
        "X": _num("distance of the centre of mass in one period, simulated (eqn_V_final)"),
        "V": _num("average velocity X / T, simulated (eqn_V_final)"),
        "W": _num("the paper's work W_{T,T1} = int f v dt = actuator_work / 2 (eqn_work; energy)"),
        "actuator_work": _num("the actuator's work int f (x2' - x1') dt over the period (energy)"),
        "actuator_work_positive": _num(
            "the positive part of actuator_work's integrand, integrated"
        ),
        "actuator_work_absolute": _num(
            "the absolute value of actuator_work's integrand, integrated (energy)"
        ),
        "dissipation": _num("energy dissipated by friction over the period"),
        "kinetic_energy_change": _num("kinetic energy at the period's end minus its start"),
        "period_error": _num("max |(d, v, u)(T) - (d, v, u)(0)|: 0 for a periodic gait"),
        "t_dmin": _num("time of minimum d (t1 = 0; eqn_excursion_compute)"),
        "t_dmax": _num("time of maximum d (t1 = 0; eqn_excursion_compute)"),
        "d_min": _num("least d = x2 - x1 over the period (distance)"),
        "d_max": _num("largest d = x2 - x1 over the period (distance)"),
        "modes": _array(mode, "the cases of TABLE I in time order"),
        "switch_times": _array(_num("a time (t1 = 0)"), "the times where the case changes"),
        "route": _route("double", "ivp"),
        "force": _array(force, "the force built from the derived values, on [0, T/2)"),
        "design": _str("--design: the force's design of case 2", enum=list(KINDS)),
        "L_attainable": _bool("E_min <= L <= E_max (eqn_excursion_compute_final_L)"),
        "H_I": _str(
            "how H and I were placed: to meet E(T) = L, or constant",
            enum=["meet E(T) = L", "constant"],
        ),
        "P_u": _num("power per unit distance W / (T X), simulated (eqn_P_U)"),
    }
    return _object(
        "the two-block worm (the gait options; no key model): one period simulated",
        props,
        title="two-block gait",
    )


def _route(*routes: str) -> dict[str, Any]:
    """The ``route`` key: ``--route``'s value, each described in words."""
    words = "; ".join(f"{r}: {ROUTE_WORDS[r]}" for r in routes)  # type: ignore[index]
    return _str(f"the simulator's route (--route; {words})", enum=list(routes))


def _ball(what: str) -> dict[str, Any]:
    return _object(
        f"{what}: the ball mid +/- rad, proved to contain the true value",
        {
            "mid": _str("the midpoint, a decimal number (digits + 3 significant digits)"),
            "rad": _num("the radius: no point of the enclosure is further from mid", minimum=0),
        },
    )


def _enclosure(links: bool) -> dict[str, Any]:
    """The verified route's ``enclosure``: a ball per number of the report."""
    keys = [
        "X",
        "V",
        "block_displacement",
        "actuator_work",
        "actuator_work_positive",
        "actuator_work_absolute",
        "dissipation",
        *(("damper_dissipation", "spring_energy_change") if links else ()),
        "kinetic_energy_change",
        "excursion_min",
        "excursion_max",
        "E",
        "period_error",
        "energy_balance_residual",
    ]
    lists = {
        "block_displacement",
        "actuator_work",
        "actuator_work_positive",
        "actuator_work_absolute",
        "dissipation",
        "damper_dissipation",
        "excursion_min",
        "excursion_max",
        "E",
    }
    props = {
        k: _array(_ball(f"{k}[i]"), f"the enclosures of {k}, entry by entry")
        if k in lists
        else _ball(f"the enclosure of {k}")
        for k in keys
    }
    props["x_end"] = _array(_ball("x_i at t_end"), "the positions at t_end, rear to front")
    props["v_end"] = _array(_ball("x_i' at t_end"), "the velocities at t_end, rear to front")
    props["event_times"] = _array(
        _ball("an event time"), "the end of every stretch of the period (events and force breaks)"
    )
    return _object("every number of the report enclosed (the verified route)", props)


def _model_simulation(
    links: bool = False, strokes: bool = False, verified: bool = False
) -> dict[str, Any]:
    per_block = "one number per block, rear to front"
    per_actuator = "one number per actuator k (blocks k and k + 1)"
    mode = _object(
        "one run of the same state of a block",
        {
            "start": _num("start (time)"),
            "end": _num("end (time)"),
            "state": _str("the block's motion", enum=["forward", "backward", "stuck"]),
        },
    )
    props: dict[str, dict[str, Any]] = {
        "model": _str("the model's name (--model)"),
        "N": _int("the number of blocks", minimum=1),
        "period": _num("the model's period T (time)"),
        "periods": _int("K, the periods simulated; the last one is reported", minimum=1),
        "t_start": _num("start of the reported period, (K - 1) T (time)"),
        "t_end": _num("end of the reported period, K T (time)"),
        "route": _route(*ROUTES),
        "accuracy": _str("what the route's numbers are accurate to, in words"),
        "energy_balance_residual": _num(
            "sum W - sum D - kinetic_energy_change of the period (energy; 0 on the rational "
            "route); with links also - sum damper_dissipation - spring_energy_change"
        ),
        "X": _num("distance of the centre of mass in the reported period"),
        "V": _num("average velocity X / T"),
        "block_displacement": _array(_num("distance"), f"displacement in the period, {per_block}"),
        "actuator_work": _array(_num("energy"), f"int f_k d_k' dt, {per_actuator}"),
        "actuator_work_positive": _array(
            _num("energy"), f"the positive part of actuator_work's integrand, {per_actuator}"
        ),
        "actuator_work_absolute": _array(
            _num("energy"), f"the absolute value of actuator_work's integrand, {per_actuator}"
        ),
        "dissipation": _array(_num("energy"), f"friction dissipation, {per_block}"),
        "damper_dissipation": _array(
            _num("energy"),
            "int c (x_j' - x_i')^2 dt per damper, in the model file's order (models with "
            "[[link]] tables only)",
        ),
        "spring_energy_change": _num(
            "the springs' stored energy at the period's end minus its start (models with "
            "[[link]] tables only)"
        ),
        "kinetic_energy_change": _num("kinetic energy at the period's end minus its start"),
        "actuator_force_min": _array(
            _num("force"),
            f"the least actuator force over the period's modes, {per_actuator} (length "
            "actuators only: the force is an output)",
        ),
        "actuator_force_max": _array(
            _num("force"), f"the largest actuator force, {per_actuator} (length actuators only)"
        ),
        "actuator_impulses": _array(
            _array(
                _array(_num("time, then impulse"), "[t, I]: an impulse I at the time t"),
                "the impulses of one actuator where the strokes' rates jump",
            ),
            "per actuator k, its impulses in the period (length actuators only; the velocities "
            "jump with the momentum kept)",
        ),
        "excursion_min": _array(_num("distance"), f"least d_k = x_{{k+1}} - x_k, {per_actuator}"),
        "excursion_max": _array(_num("distance"), f"largest d_k, {per_actuator}"),
        "E": _array(_num("distance"), f"excursion max d_k - min d_k, {per_actuator}"),
        "period_error": _num("max |state(t_end) - state(t_start)| (velocities and the d_k)"),
        "periodic": _bool("period_error at round-off (or within the ivp route's band)"),
        "crossing": _array(
            _int("an actuator k", minimum=0),
            "the actuators whose blocks k, k + 1 passed through each other (d_k < 0)",
        ),
        "drift": _or_null(
            _array(_int("an actuator k", minimum=0), "the actuators whose d_k drifts"),
            "cannot be told (one period simulated and the motion not periodic)",
        ),
        "modes": _array(
            _array(mode, "one block's states in time order"), "per block, rear to front"
        ),
    }
    stroke_keys = ("actuator_force_min", "actuator_force_max", "actuator_impulses")
    if not strokes:
        for key in stroke_keys:
            del props[key]
    if not links:
        for key in ("damper_dissipation", "spring_energy_change"):
            del props[key]
    if verified:
        props["route"] = _route("verified")
        props["digits"] = _int("--digits: each enclosure's radius <= 10^-digits max(1, |x|)")
        props["enclosure"] = _enclosure(links)
        return _object(
            "a crawler model on --route verified (has the keys model and enclosure; the "
            "numbers are the enclosures' midpoints)"
            + (", with springs or dampers" if links else ""),
            props,
            title="--model crawler, verified" + (", with links" if links else ""),
        )
    props["route"] = _route(*(r for r in ROUTES if r != "verified"))
    if links:
        return _object(
            "a crawler model with springs or dampers ([[link]] tables; has the keys model "
            "and spring_energy_change): the reported period",
            props,
            title="--model crawler with links",
        )
    if strokes:
        return _object(
            "a crawler model of length actuators (kind = 'length'; has the keys model and "
            "actuator_impulses): the reported period",
            props,
            title="--model crawler with length actuators",
        )
    return _object(
        "a crawler model (--model FILE; has the key model): the reported period",
        props,
        title="--model crawler",
    )


def simulate_schema() -> dict[str, Any]:
    """``wormsym simulate --json``: the two-block gait, or a ``--model`` crawler (oneOf).

    Returns
    -------
    dict
        The JSON Schema.
    """
    return _document(
        "simulate",
        {
            "description": "One of six objects: the two-block gait (no key model), a "
            "--model crawler (the key model), a --model crawler with springs or dampers "
            "(the keys model and spring_energy_change), one of length actuators (the keys "
            "model and actuator_impulses), and the first two on the verified route (the key "
            f"enclosure). {UNITS}",
            "oneOf": [
                _two_block_simulation(),
                _model_simulation(),
                _model_simulation(links=True),
                _model_simulation(strokes=True),
                _model_simulation(verified=True),
                _model_simulation(links=True, verified=True),
            ],
        },
    )


def _necessary_conditions() -> dict[str, Any]:
    s = _object(
        "the first-order (KKT) check of the gait (wormsym.optimize.necessary)",
        {
            "checked": _bool("the check applied (else reason says why)"),
            "holds": _or_null(
                _bool("multipliers exist to max_violation <= tolerance"), "not checked"
            ),
            "max_violation": _or_null(_num("the largest scaled KKT residual"), "not checked"),
            "excursion_multiplier": _or_null(
                _num("d value / d L from the excursion multipliers (0: E <= L inactive)"),
                "not checked, or the check fails",
            ),
            "segments": _int("segments of the gait", minimum=0),
            "variables": _int("parameters varied", minimum=0),
            "step": _num("finite-difference step, relative to each variable's unit"),
            "tolerance": _num("the largest scaled KKT residual accepted"),
            "method": _str("what was done, in words"),
            "reason": _or_null(
                _str("why the check did not apply, or why it fails"), "it applied and holds"
            ),
        },
    )
    return s


def _segments(description: str) -> dict[str, Any]:
    return _array(
        _pair(
            "one segment: [duration, force]",
            _num("duration (time)"),
            _num("the constant force f on the segment (signed)"),
        ),
        description,
    )


def _two_block_optimum() -> dict[str, Any]:
    props: dict[str, dict[str, Any]] = {
        "problem": _str(
            "--problem: energy (least P_u) or speed (greatest V)", enum=list(OBJECTIVES)
        ),
        "excursion": _str("--excursion: E(T) = L or E(T) <= L", enum=list(EXCURSIONS)),
        "cost": _cost(),
        "status": _str(
            "optimal where gap <= 1e-9 (the value meets the bound), else best_found",
            enum=["optimal", "best_found"],
        ),
        "value": _num(
            "the cost per distance of --cost (energy: P_u, P_positive or P_absolute) or V "
            "(speed) of the gait, measured by exact simulation"
        ),
        "bound": _num(
            "proved lower bound on the cost per distance (energy: f_fw / T, eqn_P_U, for every "
            "cost) or upper bound on V (speed)"
        ),
        "gap": _num(GAP, minimum=0),
        "strokes": _int("m, strokes per period", minimum=1),
        "segments": _segments("the force over one period, in time order"),
        "x1_dot0": _num("block 1's velocity at t = 0"),
        "x2_dot0": _num("block 2's velocity at t = 0"),
        "E": _num("excursion E(T) of the gait (distance)"),
        "X": _num("distance of the centre of mass in one period (eqn_V_final)"),
        "V": _num("average velocity X / T (eqn_V_final)"),
        "P_u": _num("power per unit distance W / (T X) (eqn_P_U)"),
        "P_positive": _num("positive cost per distance: (actuator_work_positive / 2) / (T X)"),
        "P_absolute": _num("absolute cost per distance: (actuator_work_absolute / 2) / (T X)"),
        "actuator_work": _num("the actuator's work int f (x2' - x1') dt over a period (energy)"),
        "actuator_work_positive": _num(
            "the positive part of actuator_work's integrand, integrated (energy)"
        ),
        "actuator_work_absolute": _num(
            "the absolute value of actuator_work's integrand, integrated (energy)"
        ),
        "paper_class_value": _or_null(
            _num("value of the best sampled gait of the paper's class, same parameters"),
            "none found (paper_class_reason says why)",
        ),
        "paper_class_reason": _or_null(
            _str("why paper_class_value is null"), "paper_class_value is a number"
        ),
        "source": _str("where the gait came from, in words"),
        "method": _str("how the gait and the bound were obtained, in words"),
        "necessary_conditions": _or_null(_necessary_conditions(), "no check was run"),
        "seconds": _num("wall time of the search (seconds)", minimum=0),
    }
    return _object(
        "the two-block worm (the constants; no key model)", props, title="two-block gait"
    )


def _model_optimum() -> dict[str, Any]:
    actuator = _object(
        "one actuator k, between blocks k and k + 1",
        {
            "actuator": _int("k", minimum=0),
            "blocks": _pair(
                "the blocks it joins, [k, k + 1]",
                _int("rear block", minimum=0),
                _int("front block", minimum=0),
            ),
            "f_u": _num("its force bound |f_k| <= f_u (force)"),
            "L": _num("the excursion asked, E_k = L (distance)"),
            "E": _num("its excursion max d_k - min d_k in the first period (distance)"),
            "W": _num("half its work over the first period (the paper's normalisation; energy)"),
            "W_positive": _num("half the positive part of its power, integrated (energy)"),
            "W_absolute": _num("half the absolute value of its power, integrated (energy)"),
            "segments": _segments("its force over one period, in time order"),
        },
    )
    props: dict[str, dict[str, Any]] = {
        "model": _str("the model's name (--model)"),
        "N": _int("the number of blocks", minimum=1),
        "problem": _str(
            "--problem: energy (least P_u) or speed (greatest V)", enum=["energy", "speed"]
        ),
        "excursion": _str("always equal: E_k = L_k", enum=["equal"]),
        "cost": _cost(),
        "status": _str(
            "optimal where gap <= 1e-9 (the value meets the bound), else best_found",
            enum=["optimal", "best_found"],
        ),
        "value": _num(
            "the cost per distance of --cost (energy: P_u, P_positive or P_absolute) or V "
            "(speed) of the first exactly simulated period"
        ),
        "bound": _or_null(
            _num(
                "proved lower bound on the cost per distance (energy: sum_i f_fw_i / (2 T), "
                "every cost) or upper bound on V"
            ),
            "no bound is proved (bound_reason says why)",
        ),
        "bound_reason": _or_null(_str("why bound is null"), "bound is a number"),
        "gap": _or_null(_num(GAP, minimum=0), "bound is null"),
        "T": _num("the model's period (time)"),
        "segments_per_period": _int(
            "K, the common force segments per period (--segments)", minimum=1
        ),
        "actuators": _array(actuator, "per actuator k"),
        "x0": _array(_num("position (distance)"), "initial positions, per block"),
        "v0": _array(_num("velocity"), "initial velocities, per block"),
        "X": _num("distance of the centre of mass in the first period"),
        "V": _num("average velocity X / T"),
        "P_u": _num("power per unit distance sum_k W_k / (T X), first period (eqn_P_U)"),
        "P_positive": _num("positive cost per distance sum_k W_positive_k / (T X)"),
        "P_absolute": _num("absolute cost per distance sum_k W_absolute_k / (T X)"),
        "period_error": _num("max |v(T) - v(0)| over the blocks (velocity)"),
        "d_drift": _num("max over k of |d_k(T) - d_k(0)| (distance)"),
        "crossing": _array(
            _int("an actuator k", minimum=0),
            "the actuators whose blocks passed through each other (d_k < 0)",
        ),
        "exact": _bool("re-simulated in rational arithmetic (always true)"),
        "starts": _int("the starts tried", minimum=0),
        "method": _str("how the gait was found and measured, in words"),
        "necessary_conditions": _necessary_conditions(),
        "seconds": _num("wall time of the search (seconds)", minimum=0),
    }
    return _object(
        "a crawler model (--model FILE; has the key model)", props, title="--model crawler"
    )


def _stroke_optimum() -> dict[str, Any]:
    """``optimize --model`` on a model of length actuators (the key ``stroke_pieces``)."""
    base = _model_optimum()["properties"]
    pair = _pair("[t, y]", _num("time"), _num("d (distance) or its rate"))
    actuator = _object(
        "one length actuator k, between blocks k and k + 1: the stroke found",
        {
            **{k: base["actuators"]["items"]["properties"][k] for k in ("actuator", "blocks")},
            "L": _num("the most excursion asked, E_k <= L (distance)"),
            "E": _num("its excursion max d_k - min d_k (distance)"),
            "form": _str("the stroke's form, the model's own", enum=["points", "rates"]),
            "points": _array(pair, "[t, d_k(t)] at the breakpoints, t from 0 to T"),
            "rates": _array(pair, "[t, d_k'(t+)] at the breakpoints (the rate after each)"),
            "rate_max": _num("max |d_k'| over the period (velocity)"),
            "force_min": _num("least actuator force over the period, impulses aside"),
            "force_max": _num("greatest actuator force over the period, impulses aside"),
            "impulses": _int("the rate jumps where it gives an impulse", minimum=0),
            **{
                k: base["actuators"]["items"]["properties"][k]
                for k in ("W", "W_positive", "W_absolute")
            },  # fmt: skip
        },
    )
    keep = ("model", "N", "problem", "cost", "status", "value", "bound_reason", "gap", "T",
            "X", "V", "P_u", "P_positive", "P_absolute", "period_error", "starts", "method",
            "necessary_conditions", "seconds")  # fmt: skip
    limit = _or_null(_array(_num("per actuator"), "one per actuator"), "no such limit")
    props = {
        **{k: base[k] for k in keep},
        "excursion": _str("always at-most: E_k <= L_k", enum=["at-most"]),
        "bound": _or_null(
            _num(
                "proved lower bound on the cost per distance (energy: sum_i f_fw_i / (2 T)) "
                "or upper bound on V under the rate limit (speed)"
            ),
            "no bound is proved (bound_reason says why)",
        ),
        "stroke_pieces": _int("K, the pieces of each stroke (--segments)", minimum=1),
        "rate_limit": limit,
        "force_limit": limit,
        "actuators": _array(actuator, "per actuator k"),
        "periods_to_orbit": _int("periods of the exact re-simulation", minimum=1),
        "exact": _bool("re-simulated in rational arithmetic (always true)"),
        "evaluations": _int("the strokes the search simulated (in doubles)", minimum=0),
    }
    return _object(
        "a crawler model of length actuators (has the keys model and stroke_pieces): the "
        "strokes found",
        props,
        title="--model crawler of length actuators",
    )


def _cost() -> dict[str, Any]:
    return _str(
        "--cost: the work the energy problem charges, net (signed, the paper's), positive "
        "(its positive part) or absolute (its absolute value); net for the speed problem",
        enum=list(COSTS),
    )


def optimize_schema() -> dict[str, Any]:
    """``wormsym optimize --json``: the two-block answer, or a ``--model`` one (oneOf).

    Returns
    -------
    dict
        The JSON Schema.
    """
    return _document(
        "optimize",
        {
            "description": "The best gait found beside a proved bound; one of three objects: "
            "the two-block worm (no key model), a --model crawler (the key model) or one of "
            f"length actuators (the keys model and stroke_pieces). {UNITS}",
            "oneOf": [_two_block_optimum(), _model_optimum(), _stroke_optimum()],
        },
    )


def models_schema() -> dict[str, Any]:
    """``wormsym models --json``: the built-in models.

    Returns
    -------
    dict
        The JSON Schema.
    """
    model = _object(
        "one built-in model",
        {
            "name": _str("its name (for --model)"),
            "description": _str("what it is, in words"),
            "blocks": _int("the number of blocks", minimum=1),
            "actuators": _int("the number of actuators", minimum=0),
            "period": _num("its period T (time)"),
        },
    )
    return _document(
        "models",
        _object(
            "The built-in crawler models (for simulate --model)",
            {"models": _array(model, "one object per model, in the listing's order")},
        ),
    )


def export_schema() -> dict[str, Any]:
    """``wormsym export --json``: the files written.

    Returns
    -------
    dict
        The JSON Schema.
    """
    return _document(
        "export",
        _object(
            "The formulas written as code in one language",
            {
                "lang": _str("--lang: the language"),
                "out": _str("--out: the folder written (as given)"),
                "files": _array(_str("a path"), "the files written, in --out"),
            },
        ),
    )


def export_model_schema() -> dict[str, Any]:
    """``wormsym export-model --json``: the MJCF file written.

    Returns
    -------
    dict
        The JSON Schema.
    """
    return _document(
        "export-model",
        _object(
            "A crawler model written for MuJoCo",
            {
                "model": _str("--model: the model file or built-in name"),
                "setting": _str("--setting: MuJoCo's options", enum=["default", "tight"]),
                "mjcf": _str("the path of the MJCF (XML) file written"),
            },
        ),
    )


def reproduce_schema() -> dict[str, Any]:
    """``wormsym reproduce --json``: the files and the results table.

    Returns
    -------
    dict
        The JSON Schema.
    """
    from wormsym.paper.reproduce import COLUMNS

    value = ["number", "string", "array"]
    texts = {
        "quantity": _str("what is compared"),
        "paper": _or_null(
            _typed(value, "the paper's value (a number, a text, or an interval [lo, hi])"),
            "the paper prints none",
        ),
        "wormsym": _typed(value, "wormsym's value (a number, a text, or an interval [lo, hi])"),
        "agrees": _or_null(_bool("the two agree"), "nothing to compare (the paper prints none)"),
        "explanation": _str("why they agree or not, in words"),
    }
    row = _object("one row of results.json", {k: texts[k] for k in COLUMNS})
    return _document(
        "reproduce",
        _object(
            "The paper's Simulations section reproduced: the files and the table",
            {
                "out": _str("the folder written (--out)"),
                "files": _array(_str("a path"), "the figures and tables written"),
                "results": _array(row, "the paper-vs-wormsym table (results.json)"),
            },
        ),
    )


def derive_schema() -> dict[str, Any]:
    """``wormsym derive --json``: every derived result, the register, the extensions.

    Returns
    -------
    dict
        The JSON Schema.
    """
    from wormsym.paper.register.core import STATUSES

    texts = {
        "sympy": _str("the result as SymPy text (wormsym derive)"),
        "latex": _str("the result as LaTeX (wormsym derive --latex)"),
    }
    result = _object("one derived result", texts)
    section = {
        "type": "object",
        "description": "one section of the paper: result name -> result, in order",
        "additionalProperties": result,
    }
    entry = _object(
        "one entry of the equation register",
        {
            "label": _str("the paper's label (or unlabelled:...)"),
            "title": _str("what the entry is"),
            "status": _str("printed vs derived", enum=list(STATUSES)),
            "section": _str("the paper's section"),
            "note": _str("the finding, in words (may be empty)"),
            "evidence": _str("the test that settles it (may be empty)"),
        },
    )
    extension = _object(
        "one extension beyond the paper",
        {
            "label": _str("its label (ext:...)"),
            "title": _str("what it is"),
            "generalises": _str("the paper label it reduces to"),
            **texts,
        },
    )
    counts = _object(
        "the number of register entries of each status",
        {s: _int(f"entries with status {s!r}", minimum=0) for s in STATUSES},
    )
    return _document(
        "derive",
        _object(
            "Every derived result of the paper and the equation register",
            {
                "results": {
                    "type": "object",
                    "description": "section -> (name -> result), in the paper's order",
                    "additionalProperties": section,
                },
                "register": _array(entry, "every entry of the register, in the paper's order"),
                "register_counts": counts,
                "extensions": _array(extension, "every extension"),
            },
        ),
    )


#: verb -> its schema function (every verb with ``--json``)
SCHEMAS = {
    "derive": derive_schema,
    "evaluate": evaluate_schema,
    "simulate": simulate_schema,
    "models": models_schema,
    "export": export_schema,
    "export-model": export_model_schema,
    "reproduce": reproduce_schema,
    "optimize": optimize_schema,
}


def schema(verb: str) -> dict[str, Any]:
    """The JSON Schema of ``wormsym VERB --json``.

    Parameters
    ----------
    verb : str
        A verb with ``--json`` (a key of :data:`SCHEMAS`).

    Returns
    -------
    dict
        The schema (draft 2020-12).
    """
    return SCHEMAS[verb]()


def schema_text(verb: str) -> str:
    """:func:`schema` as the JSON text ``wormsym VERB --json-schema`` prints.

    Parameters
    ----------
    verb : str
        A verb with ``--json``.

    Returns
    -------
    str
        Indented JSON.
    """
    return json.dumps(schema(verb), indent=2)
