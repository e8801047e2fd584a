"""wormsym.optimize.chain_search: N-block crawler optimisation."""

from __future__ import annotations


def test_three_block_crawler_energy_reaches_its_floor():
    """Stretch: on the three-piece model the search finds a gait at the N-block floor."""
    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import energy_floor_chain, optimize_crawler

    m = load_model("three-piece")
    g = optimize_crawler(m, "energy", f_u=5.0, L=4.0, n_random=0, budget=20, progress=False)
    assert g is not None
    assert all(abs(e - 4.0) <= 1e-9 * 4.0 for e in g.excursions)
    assert g.period_error <= 1e-9 and g.d_drift <= 1e-9
    assert abs(g.P_u - energy_floor_chain(m)) <= 1e-12
