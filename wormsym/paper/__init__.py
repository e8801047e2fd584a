"""The paper itself: what it printed, compared, and its examples reproduced.

Its printed formulas (``printed``, for comparison only), the equation register by
paper section (``register``), the worked example (``examples``), the second problem
as the paper places it (``second_problem``), independent checks of the optimal
control (``checks``) and the reproduction of the Simulations section
(``reproduce``).
"""
