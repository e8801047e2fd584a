"""The paper's numbering of the eight modes (TABLE I, ``tbl_cases``).

Plain data, no SymPy: shared by the symbolic model and the simulator, which must
not import each other.
"""

from __future__ import annotations

#: case -> (sign f, sign x1', sign x2')
CASE_SIGNS: dict[int, tuple[int, int, int]] = {
    1: (+1, +1, -1),
    2: (+1, +1, +1),
    3: (+1, -1, +1),
    4: (-1, -1, +1),
    5: (-1, +1, +1),
    6: (-1, +1, -1),
    7: (+1, -1, -1),
    8: (-1, -1, -1),
}

_CASE_OF = {v: k for k, v in CASE_SIGNS.items()}


def case_of(sign_f: int, sign_x1: int, sign_x2: int) -> int | None:
    """The case number of a sign combination; ``None`` if a velocity (or f) is zero."""
    return _CASE_OF.get((sign_f, sign_x1, sign_x2))
