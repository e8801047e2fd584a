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
