"""Register, section "Simulations": the figures (their numbers: ``wormsym reproduce``)."""

from __future__ import annotations

from wormsym.paper.register.core import Record

SECTION = "Simulations"

RECORDS = (
    Record("fig_sim_P_U", "Fig. 3: P_u over (T1r, Tminr)", "not a formula"),
    Record("fig_opt_f", "Fig. 4: the optimal force", "not a formula"),
    Record("fig_sim_x", "Fig. 5: x1, x2 and the centre of mass", "not a formula"),
)
