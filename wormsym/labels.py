"""Names of the conditions checked on inputs (no SymPy: shared by all layers)."""

#: the paper's label of each gait variable's bound
BOUND_LABEL = {
    "T1": "eqn_bound_final_T1 (with the v1 interval non-empty)",
    "u1": "eqn_bound_final_u",
    "v1": "eqn_bound_final_v (as derived; see the register)",
    "Tmin": "eqn_bound_final_Tmin",
}


def unattainable_message(L: float, E_min: float, E_max: float) -> str:
    """The error for ``E(T) = L`` out of reach (``--strict``)."""
    return (
        f"E(T) = L cannot be met (eqn_excursion_compute_final_L): L = {L:.12g}, "
        f"attainable interval [{E_min:.12g}, {E_max:.12g}] for these (T1, u1, v1, Tmin) "
        "with the optimal G"
    )


#: the condition of eta > 1
ETA_MESSAGE = (
    "f_u > f_bw (eta > 1) is needed: with f_u = f_bw the only admissible force "
    "is F = f_bw and the switching times tau1, tau2 of STEP 3 are undefined"
)


#: The conditions on the physical constants in the order they are checked, each
#: ``(left, relation, right, name)``; ``left relation right`` must hold, ``right`` a
#: parameter name or a number. One declared source for the numeric evaluators
#: (:mod:`wormsym.numeric`) and the exported JavaScript (the book's Explore page).
CONSTANT_RULES: tuple[tuple[str, str, str | int, str], ...] = (
    ("f_fw", ">", 0, "f_fw > 0"),
    ("f_bw", ">", 0, "f_bw > 0"),
    ("f_bw", ">=", "f_fw", "f_bw >= f_fw"),
    ("f_bw", "!=", "f_fw", "f_bw > f_fw (beta > 0)"),
    ("T", ">", 0, "T > 0"),
    ("L", ">", 0, "L > 0"),
    ("f_u", ">", "f_bw", ETA_MESSAGE),
)

#: The bounds of STEP 4 in the order they are checked, each ``(variable, parameters
#: needed, lower-bound formula or None (0), upper-bound formula, open interval)``; the
#: bound formulas are in the catalogue.
GAIT_BOUNDS: tuple[tuple[str, tuple[str, ...], str | None, str, bool], ...] = (
    ("T1", ("T", "f_bw", "f_fw", "f_u", "T1"), None, "T1_hi", True),
    ("u1", ("T", "f_bw", "f_fw", "T1", "u1"), "u1_lo", "u1_hi", False),
    ("v1", ("f_bw", "f_fw", "f_u", "T", "T1", "u1", "v1"), "v1_lo", "v1_hi", False),
    ("Tmin", ("T", "f_bw", "f_fw", "f_u", "T1", "u1", "Tmin"), "Tmin_lo", "Tmin_hi", False),
)
