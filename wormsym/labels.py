"""Names of the conditions checked on inputs (no SymPy: shared by all layers)."""

#: the paper's label of each gait variable's bound
BOUND_LABEL = {
    "T1": "eqn_bound_final_T1 (with the v1 interval non-empty)",
    "u1": "eqn_bound_final_u",
    "v1": "eqn_bound_final_v (as derived; see the register)",
    "Tmin": "eqn_bound_final_Tmin",
}

#: the condition of eta > 1
ETA_MESSAGE = (
    "f_u > f_bw (eta > 1) is needed: with f_u = f_bw the only admissible force "
    "is F = f_bw and the switching times tau1, tau2 of STEP 3 are undefined"
)
