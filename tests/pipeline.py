"""Helpers for the simulator tests: a gait point through the package's one pipeline."""

from wormsym.design import half_period_arcs, period_force
from wormsym.model.symbols import T1, L, T, Tmin, f_bw, f_fw, f_u, u1, v1


def _values(p):
    return {k: p[k] for k in ("T2", "T3", "H_end", "G_mid", "G_end", "I_end", "tau1", "tau2")}


def _params(p):
    return {"T": p[T], "T1": p[T1], "Tmin": p[Tmin], "f_bw": p[f_bw], "f_u": p[f_u]}


def _run(p, kind, route="double"):
    """The package's one pipeline (design.simulate_gait) with the point's exact values."""
    from fractions import Fraction

    from wormsym.design import simulate_gait
    from wormsym.model.params import GaitParameters

    vals = {k: Fraction(int(v.p), int(v.q)) for k, v in _values(p).items()}
    vals["L_attainable"] = False  # the constant H and I of the derived boundary values
    names = {"T": T, "f_bw": f_bw, "f_fw": f_fw, "f_u": f_u, "L": L}
    names.update({"T1": T1, "u1": u1, "v1": v1, "Tmin": Tmin})
    gp = GaitParameters(**{k: Fraction(int(p[s].p), int(p[s].q)) for k, s in names.items()})
    run = simulate_gait(gp, kind, route=route, values=vals)
    # the pipeline's force is the documented one: the arcs, mirrored with f(t + T/2) = -f(t)
    prm = {k: Fraction(int(v.p), int(v.q)) for k, v in _params(p).items()}
    assert run.force == period_force(half_period_arcs(vals, prm, kind), prm["T"])
    return run.result, run.arcs
