"""wormsym.model.cases: the paper's numbering of the eight modes (TABLE I)."""

import itertools

from wormsym.model.cases import CASE_SIGNS, case_of


def test_eight_cases_are_the_eight_sign_combinations():
    assert sorted(CASE_SIGNS) == list(range(1, 9))
    assert set(CASE_SIGNS.values()) == set(itertools.product((1, -1), repeat=3))


def test_table_one_rows():
    # TABLE I of the paper (tbl_cases), column by column: sign of f, x1', x2'
    f = "+++---+-"
    x1 = "++--++--"
    x2 = "-++++---"
    sign = {"+": 1, "-": -1}
    for case in range(1, 9):
        want = tuple(sign[row[case - 1]] for row in (f, x1, x2))
        assert CASE_SIGNS[case] == want, case


def test_case_of_inverts_the_table_and_a_zero_has_no_case():
    for case, signs in CASE_SIGNS.items():
        assert case_of(*signs) == case
    for signs in ((0, 1, 1), (1, 0, -1), (-1, 1, 0), (0, 0, 0)):
        assert case_of(*signs) is None
