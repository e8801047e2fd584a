r"""Bounds valid for every admissible periodic force (numeric, SymPy-free).

The closed forms are derived in :mod:`wormsym.optimize.symbolic`; a test checks that
these functions equal them. Notation: unit masses, ``alpha = (f_fw + f_bw)/2``,
``beta = (f_bw - f_fw)/2``, ``u = (x1' + x2')/2``, ``v = (x2' - x1')/2``, ``d = x2 - x1``.

Proofs (written out in ``derivations/10-optimality.md``)
--------------------------------------------------------
Friction is monotone: the friction force ``F(w)`` of a block is ``f_fw`` for ``w > 0``,
``-f_bw`` for ``w < 0`` and lies in ``[-f_bw, f_fw]`` at rest, so ``x2' > x1'`` implies
``F2 >= F1``. With ``v' = f - (F2 - F1)/2`` and ``|f| <= f_u``:

(R) while ``v > 0``: ``v' <= f_u`` and ``v' >= -(f_u + alpha)``; symmetric for ``v < 0``.

*Largest excursion* (:func:`max_excursion`). ``d`` rises by ``L`` from its minimum to its
maximum and falls by ``L`` back; one of the two stretches, of length ``tau``, is at most
``T/2`` long. Say it is the rise, from ``t = 0`` to ``t = tau``; ``v = 0`` at both ends (extrema
of ``d``). By (R), ``v(t) <= f_u t`` (a positive stretch of ``v`` starts from 0 and rises at
rate ``<= f_u``) and ``v(t) <= (f_u + alpha)(tau - t)``, so
``L <= int 2 v_+ dt <= 2 int min(f_u t, (f_u + alpha)(tau - t)) dt = kappa tau^2`` with
``1/kappa = 1/f_u + 1/(f_u + alpha)``: ``L <= kappa T^2 / 4``.

*Largest excursion with the impulse* (:func:`excursion_limit`). With ``rho = u' + f_fw``
(impulse identity, ``0 <= rho <= alpha``) the rates of (R) sharpen: ``v' = f - (F2 - F1)/2`` and
``F2 - F1 = 2 F2 - 2 f_fw + 2 rho <= 2 rho`` (every friction force is at most ``f_fw``), so
``v' >= -(f_u + rho)``, and ``v' <= f_u`` while ``v > 0`` (monotonicity); symmetrically for
``v < 0``. On the rise of ``d`` from its minimum to its maximum (length ``tau_1``, impulse
``P_1 = int rho dt`` on it, ``v = 0`` at both ends) ``v(t) <= f_u t`` and, from the first zero of
``v`` after ``t``, ``v(t) <= f_u (tau_1 - t) + min(P_1, alpha (tau_1 - t))``. So
``L <= A(tau_1, P_1) = 2 int_0^tau_1 min(f_u t, f_u s + min(P_1, alpha s)) dt`` (``s = tau_1 - t``),
likewise ``L <= A(tau_2, P_2)`` on the fall, with ``tau_1 + tau_2 = T`` and
``P_1 + P_2 = f_fw T`` (``u`` returns). ``A`` grows in both arguments and is a closed form
(two linear pieces meet); the function returns ``max over (tau_1, P_1) of min(A(tau_1, P_1),
A(T - tau_1, f_fw T - P_1))``, maximised over ``P_1`` by bisection at the crossing and over
``tau_1`` on a grid whose cells are bounded by their corners (an upper bound by
construction). Without the impulse budget (``P_1 = infinity``) ``A = kappa tau^2``: the bound
is never above :func:`max_excursion`.

*Speed bound* (:func:`speed_bound`). (i) On a swing with ``|v| > h`` during a time
``delta > 0``, ``d`` moves at least ``h^2/f_u + 2 h delta + h^2/(f_u + alpha)``
(rise, plateau, fall) and at most ``L``; the swing lasts at least ``delta + h/kappa``.
Hence the fraction of any period with ``|v| > h`` is at most
``phi(h) = (L - h^2/kappa) / (L + h^2/kappa)`` (and 0 for ``h^2 >= kappa L``).
(ii) Where ``u > |v|`` both blocks slide forward and ``u' = -f_fw``; where
``0 < u <= |v|`` one block slides backward or sticks and ``u' <= beta`` (stuck block:
``F >= -f_bw``). On each maximal interval where ``u > h >= 0`` the integral of ``u'``
vanishes, so ``|v| >= u > h`` on at least a fraction ``theta = f_fw / alpha`` of it.
Hence ``meas{u > h} <= T min(1, phi(h)/theta)`` and, integrating over ``h`` (layer
cake), ``V = mean(u) <= int_0^{sqrt(kappa L)} min(1, phi(h)/theta) dh``. The bound
increases with ``L``, so it also bounds the variant ``E <= L``.

*Speed bound from the period* (:func:`speed_bound_period`). The momentum ``x1' + x2'``
returns, so the friction forces integrate to zero: ``int (F1 + F2) dt = 0``. A block
sliding forward has ``F = f_fw``, any other block ``F >= -f_bw``; so the time ``S`` the two
blocks together spend not sliding forward is at least ``2 T f_fw / (f_fw + f_bw)``. A
forward stretch of block ``i`` (of length ``l``, from rest to rest) rises at rate
``<= f_u - f_fw`` and falls at rate ``<= f_u + f_fw``, so the block moves at most
``kappa' l^2 / 2`` on it, ``kappa' = (f_u^2 - f_fw^2)/(2 f_u)``; by convexity
``X <= kappa' (T - s_i)^2 / 2`` for a block that stops (``s_i`` its time not sliding
forward). One of the blocks has ``s_i >= S/2`` (a block that never stops leaves
``s_j = S`` to the other), hence ``V = X/T <= kappa' T / (2 (1 + rho)^2)``, ``rho = f_fw/f_bw``,
for every periodic gait whatever its excursion. The relay gait at full pump and relay
force reaches ``(1 - rho^2)/(1 - (f_fw/f_u)^2)`` of it.

*Speed bound with whole swings* (:func:`speed_bound_swings`). Step (i) above spreads the
time with ``|v| > h`` over a real number of swings. The swings are whole: each lobe (a
maximal interval where ``v`` keeps its sign; ``d`` moves monotonically on it, by at most
``L``) on which ``|v|`` exceeds ``h`` holds ``|v| > h`` for a time
``delta <= X(h) = (L - h^2/kappa) / (2 h)`` and lasts at least ``delta + c(h)``,
``c(h) = h/kappa`` (its rise from 0 to ``h`` and fall back, disjoint from that time). With
``n`` such lobes, ``meas{|v| > h} <= min(n X, T - n c)``, hence
``meas{|v| > h} <= M(h) = max over integers n >= 0 of min(n X(h), T - n c(h))``. The real
maximum over ``n`` is ``T phi(h)``, so ``M <= T phi`` and this bound is never above
:func:`speed_bound`. Step (ii) gives ``V <= (1/T) int_0^{sqrt(kappa L)} min(T, M(h)/theta) dh``.
For each ``n``, ``min(n X, T - n c)`` does not increase with ``h`` (``X`` falls, ``c`` rises),
so the integrand does not increase either: its left Riemann sum is an upper bound, and the
function returns that sum (with ``n_grid`` cells; the right sum, a lower estimate of the
integral, is within ``T sqrt(kappa L) / n_grid`` of it). It increases with ``L``, so it also
bounds ``E <= L``.

*Impulse identity* (:func:`impulse_mean`). Let ``rho = u' + f_fw`` (``>= 0``: every friction
force is ``<= f_fw``; ``rho = 0`` while both blocks slide forward, ``rho <= alpha`` while
``u > 0``). Over a period, ``int rho dt = f_fw T`` (momentum) and, from ``(u^2)' = 2 u u'``,
``int u rho dt = f_fw int u dt``: the speed is the impulse-weighted mean of ``u``,
``V = int u rho dt / (f_fw T)`` (more generally ``int g(u) rho = f_fw int g(u)`` for every
``g``). The impulse is delivered only where a block does not slide forward, and there
``|v| >= u``: a fast gait must take its impulse at high ``u``, with ``|v|`` as high.

*Speed bound with a slow centre of mass* (:func:`speed_bound_slow_u`). ``u`` moves slowly:
``u' >= -f_fw`` (every friction force is at most ``f_fw``) and, since ``u >= 0`` on every
periodic motion (``wormsym.paper.register``, ``unlabelled:u_nonnegative``), ``u' <= beta``.
Let ``m = min u``. (a) ``rho = u' + f_fw`` lies in ``[0, alpha]`` and integrates to
``f_fw T``, so ``rho > 0`` on a set of measure at least ``theta T``; there some block does not
slide forward and ``|v| >= u >= m``. So ``meas{|v| > h} >= theta T`` for every ``h < m``, and
with the whole-swing bound ``meas{|v| > h} <= M(h)``: ``m <= h* = sup{h : M(h) >= theta T}``.
(b) For ``h >= m``, in a period starting at a minimum, ``u`` rises from ``m`` to ``h`` (at rate
``<= beta``) before it first exceeds ``h`` and falls from ``h`` back to ``m`` (at rate
``<= f_fw``) after it last does, both while ``u <= h``: ``meas{u > h} <= T - (h - m) r``,
``r = 1/beta + 1/f_fw``. With step (ii) of the layer-cake bound,
``V <= (1/T) int_0^{sqrt(kappa L)} min(T, M(h)/theta, T - (h - h*)_+ r) dh`` (the bound grows
with ``m``, so ``m = h*`` is the worst case). Every term of the integrand falls with ``h``: the
left Riemann sum is an upper bound, and ``h*`` is taken at the first grid point where
``M < theta T`` (at or above the true one). Never above :func:`speed_bound_swings`; it
increases with ``L``.

*Per-lobe inequalities* (:mod:`wormsym.optimize.lobe_bound`). Split a
period into *runs*, maximal intervals where ``v`` keeps a weak sign (``v = 0`` at their
ends; there is an even number of them, rising and falling alternately). On run ``k`` (length
``tau``) ``d`` moves monotonically by ``e = 2 int |v| dt``; ``e <= E`` (``d`` stays inside its
range) and the rises add up to the falls (``d`` returns). Let ``rho = u' + f_fw`` (impulse
identity), ``P = int rho dt`` and ``C = int u rho dt`` over the run: ``sum P = f_fw T`` and
``sum C = f_fw T V`` over the period. Facts used: (a) ``0 <= rho <= alpha`` almost
everywhere: every friction force is at most ``f_fw``; where ``u > 0`` a block slides forward
(its force is ``f_fw``) and the other's is ``>= -f_bw``; where ``u = 0`` on a set of positive
measure ``u' = 0`` there (this uses ``u >= 0``, ``unlabelled:u_nonnegative``); (b) where
``rho > 0`` some friction force is below ``f_fw``, so that block does not slide forward and
``u <= |v|`` (``min(x1', x2') = u - |v|``); (c) where ``rho = 0`` both forces equal ``f_fw``, so
``v' = f`` and ``|v'| <= f_u``. Let ``t_a``, ``t_b`` be the first and the last instant of the
run's impulse set ``{rho > 0}``, ``u_a = u(t_a)``, ``u_b = u(t_b)``, ``D = t_b - t_a``. By (b)
and continuity ``|v| >= u`` at ``t_a`` and ``t_b``. (1) On ``[t_a, t_b]``, ``u = u_a + R - f_fw
(t - t_a)`` with ``R(t) = int_{t_a}^t rho <= alpha (t - t_a)``, so ``int (t - t_a) dR >= P^2 /
(2 alpha)`` and ``C = u_a P + P^2/2 - f_fw int (t - t_a) dR <= (u_a + beta P / (2 alpha)) P``.
(2) Before ``t_a`` and after ``t_b`` the run has no impulse, so by (c) ``|v|`` climbs from 0 to
``|v(t_a)| >= u_a`` and falls from ``|v(t_b)| >= u_b`` to 0 at rate ``<= f_u``: those stretches
last at least ``u_a/f_u`` and ``u_b/f_u`` and ``d`` moves at least ``u_a^2/f_u + u_b^2/f_u`` on
them; on the impulse set ``|v| >= u`` and, by (a) and ``u >= 0`` (``u rho <= alpha u``),
``int u dt >= C/alpha``. Hence
``e >= (u_a^2 + u_b^2)/f_u + 2 C / alpha`` and ``tau >= (u_a + u_b)/f_u + D``. (3) ``rho <= alpha``
gives ``D >= P/alpha``, and ``u_b - u_a = P - f_fw D`` (``u' = rho - f_fw``). (4) Every run has
``e <= kappa tau^2`` (the largest-excursion argument on one run). The best gait known at
``L = 20`` (four lobes, ``V = 5.158009``) meets (1)-(3) with equality on every run with impulse.
These inequalities define a finite-dimensional relaxation: maximise ``sum C / (f_fw T)`` over
sets of runs that satisfy them with ``sum tau = T``, ``sum P = f_fw T``, rises equal to falls,
``e <= L``. Its supremum bounds ``V``; :func:`wormsym.optimize.lobe_bound.lobe_relaxation`
returns a local search's best point of it (a lower estimate of the supremum, 5.3414 at
``L = 20``).

*Per-lobe bound* (:func:`wormsym.optimize.lobe_bound.speed_bound_lobes`). The relaxation
bounded from above, with every step an inequality. (1) With ``s = u_a + u_b`` and
``g = D - P/alpha >= 0``, (3) gives ``u_a = (s - P + f_fw D)/2``, so ``u_a + beta P/(2 alpha) =
(s + f_fw g)/2`` (``1 - beta/alpha = f_fw/alpha``), and (2) gives ``g <= tau - s/f_u - P/alpha``:
``C <= a P - k P^2`` with ``a = (s (1 - f_fw/f_u) + f_fw tau)/2``, ``k = f_fw/(2 alpha)``. With
``u_a^2 + u_b^2 >= s^2/2``, a run's least excursion ``lo = (u_a^2 + u_b^2)/f_u + 2C/alpha``
(``<= e``) gives ``C <= alpha (lo - s^2/(2 f_u))/2``, and ``0 <= s <= f_u tau``,
``s^2 <= 2 f_u lo``. (2) Price the impulse: for every real ``mu``,
``sum C = sum (C - mu P) + mu sum P = sum (C - mu P) + mu f_fw T``. A run's ``C - mu P`` is at
most ``w(tau, lo)``, the largest of ``min(a P - k P^2, alpha (lo - s^2/(2 f_u))/2) - mu P`` over
those ``s`` and ``0 <= P <= alpha (tau - s/f_u)`` (0 for a run without impulse); ``w`` grows
with ``tau`` and with ``lo`` (its constraints loosen), and ``lo <= e <= min(L, kappa tau^2)``.
On a cell of ``s`` the largest value is at most that with ``a`` at the cell's top and the
other terms at its bottom, a concave function of ``P``, maximised exactly over its
candidates: the parabola's clipped stationary point, its two crossings of the constant and
the end of the range (:func:`wormsym.optimize.lobe_bound.run_value_table`). (3) The balance:
the rises' ``e`` add up to the falls', and each ``e`` lies in ``[lo, min(L, kappa tau^2)]``,
so the rises' ``lo`` add up to at most the falls' ``sum min(L, kappa tau^2)``, which is at most
``K(t) = q L + min(L, kappa (t - q t_L)^2)`` for the falls' total time ``t`` (``t_L =
sqrt(L/kappa)``, ``q = floor(t/t_L)``: ``min(L, kappa tau^2)`` is convex up to ``t_L`` and flat
after, so two short runs merge without losing capacity), and symmetrically.
(4) On a grid (``h = T/N``, ``delta = L/M``) a run with ``tau`` in ``((i-1)h, ih]`` and ``lo`` in
``((j-1)delta, j delta]`` is worth at most ``W_ij = w(ih, j delta)`` and uses more than
``(i-1)h`` of time and ``(j-1) delta`` of ``lo``. A run with ``tau <= h`` is worth at most
``(a - mu) P <= (f_u h/2 - mu) P <= c tau`` with ``c = alpha (f_u h/2 - mu)_+``
(``a <= f_u tau/2``, ``P <= alpha tau``): with ``q = floor(t/h)`` for the total time ``t`` of
such runs of one sign, they are worth less than ``c h (q + 1)``, and the others of that sign
use at most ``n - q`` cells of its ``n`` (their ``tau`` exceed ``(i-1) h``). The largest sum
``G(n, m)`` of ``W`` over runs of one sign with ``sum (i-1) <= n`` and ``sum (j-1) <= m`` is an
unbounded knapsack, solved exactly by dynamic programming over ``n``, then replaced by
``max over q of G(n - q, m) + c h (q + 1)`` for the short runs (``= G`` when
``mu >= f_u h/2``, where they are worth nothing; their ``lo`` is dropped from the balance, a
relaxation); with ``n_r =
floor(t_r/h)`` for the rises' time ``t_r`` (the falls have ``t_f <= T - n_r h``),
``sum (C - mu P) <= max over n_r of G(n_r, floor(K(T - n_r h)/delta)) + G(N - n_r,
floor(K((n_r + 1) h)/delta))``. So ``V <= (mu f_fw T + that)/(f_fw T)`` for every admissible
gait with ``E <= L``, for every real ``mu`` and every grid; the choice of ``mu`` (a golden
section on a coarse grid: the value is convex in ``mu``) only makes it tighter. Two
equal unit masses; it bounds every gait with ``E <= L`` directly (each run's ``e`` is at most
``L``), so ``E = L`` too; its computed values on different grids need not grow with ``L``.

*Speed bound of an N-block crawler* (:func:`speed_bound_chain`). Blocks of masses ``m_i``
and friction ``f_fw,i <= f_bw,i``, actuator ``k`` between blocks ``k`` and ``k+1`` with
``|f_k| <= f_u,k``, no links; ``g_i`` is the sum of the bounds of the actuators at block
``i``. The argument of the period bound, per block: (a) the momentum ``sum m_i x_i'``
returns, so ``int sum F_i dt = 0``; a block sliding forward has ``F_i = f_fw,i``, any other
``F_i >= -f_bw,i``, so the times ``s_i`` block ``i`` spends not sliding forward satisfy
``sum c_i s_i >= T sum f_fw,i``, ``c_i = f_fw,i + f_bw,i``. (b) While block ``i`` slides
forward, ``m_i x_i'' <= g_i - f_fw,i`` and ``>= -(g_i + f_fw,i)``; a forward stretch of length
``l`` (from rest to rest) moves it at most ``kappa'_i l^2 / 2``,
``kappa'_i = (g_i^2 - f_fw,i^2) / (2 g_i m_i)`` (0 when ``g_i <= f_fw,i``), and by convexity
``X_i <= kappa'_i (T - s_i)^2 / 2`` when ``s_i > 0``. With ``X = min_i X_i`` (every block
moves ``X`` on a gait, whose ``d_k`` are periodic) each block has ``s_i = 0`` or
``s_i <= T - sqrt(2 X / kappa'_i)``, so (a) gives
``sum_i c_i (T - sqrt(2 X / kappa'_i))_+ >= T sum_i f_fw,i``. The left side falls with
``X``: ``X <= X*``, its root, found exactly (it is piecewise linear in ``sqrt(2 X)``), and
``V <= X*/T``. Only velocities that return are used (``X`` is the least block's distance).
For two unit masses of one friction, ``X*/T`` is :func:`speed_bound_period`; the relay gait
with ``c = f_bw = f_u`` reaches it.

*The anisotropy bound* (:func:`speed_bound_anisotropy`). Write each friction force as
``F_i = alpha s_i - beta`` with ``s_i = sign(x_i')`` when sliding and ``s_i`` in ``[-1, 1]`` at
rest, and ``sigma = (s_1 + s_2)/2``; then ``u' = beta - alpha sigma``. Every periodic motion has
``u >= 0`` (``wormsym.paper.register``, ``unlabelled:u_nonnegative``), and where ``u > 0``
friction's monotonicity gives ``sigma >= 0`` (where ``u = 0`` on a set of positive measure,
``u' = 0`` there and ``sigma = beta/alpha``): ``u' <= beta`` almost everywhere, and
``int sigma dt = beta T / alpha`` (``u`` returns). ``sigma = 1`` exactly while both blocks slide
forward, so that set ``B`` has measure at most ``beta T / alpha``. ``d`` returns, so ``v``
vanishes at some ``t0``; by (R) ``|v| <= f_u (t - t0)`` after ``t0`` and
``<= (f_u + alpha)(t0 - t)`` before it, so every interval around ``t0`` on which ``|v| <= h``
is at least ``h / kappa`` long; it leaves ``B`` once ``h / kappa > beta T / alpha``. There, one
block does not slide forward and ``u <= |v| <= h``: some ``t1`` has
``u(t1) <= kappa beta T / alpha`` (in the limit). From ``t1``, ``u`` rises at rate ``<= beta``, so
``u(t) <= u(t1) + beta (t - t1)`` over the next period and
``V = mean(u) <= beta T (1/2 + kappa / alpha)``: linear in ``beta = (f_bw - f_fw)/2``, it
vanishes at isotropy, where every periodic gait stands still.

*Energy from the anisotropy bound* (:func:`energy_bound_speed`). The dissipation, which
is the actuator's work, is ``sum_i f_fw a_i + f_bw b_i`` with block ``i`` sliding ``a_i``
forward and ``b_i`` backward, ``a_i - b_i = X``; ``d`` travels ``2E`` per period and
``|d'| <= |x_1'| + |x_2'|``, so ``sum_i (a_i + b_i) >= 2E``: ``sum b_i >= E - X``. Hence
``W >= f_fw X + alpha (E - X)_+`` (``W`` half the work) and
``P_u = W / (T X) >= f_fw / T + (alpha / T) (E / X - 1)_+``, falling with ``X``: any speed
bound ``X <= T V_max`` gives ``P_u >= f_fw/T + (alpha/T)(E/(T V_max) - 1)_+``, which grows
like ``1/beta`` as the anisotropy vanishes.

*Energy from the turns* (:func:`energy_bound_turns`). Pointwise ``|x_2' - x_1'| = |x_1'| +
|x_2'| - 2 min(|x_1'|, |x_2'|)`` where the two velocities have one sign, and ``d`` travels at
least ``2E``: ``2E <= 2X + 2 sum b_i - 2 int_F (u - |v|) dt`` with ``F`` the set where both
blocks slide forward (there ``min(x_1', x_2') = u - |v|``), so ``sum b_i >= E - X +
int_F (u - |v|)``. At a turn ``z`` of ``d`` where ``u(z) = u_z > 0``, ``F`` holds the
interval around ``z`` where ``u - |v| > 0``; on it ``u' = -f_fw`` and ``|v'| <= f_u``, so
``u - |v| >= u_z - (f_u - f_fw)(z - t)`` before ``z`` and ``>= u_z - (f_u + f_fw)(t - z)`` after:
``int_F (u - |v|) >= f_u u_z^2 / (f_u^2 - f_fw^2)``; the stretches of different turns are
disjoint when an impulse instant lies between them (there ``|v| >= u``). Number the windows
of the impulse-windows bound (below) ``k = 1 .. n``, with ``x_k = u_a(k)`` and the shares
``p_k = P_k / (f_fw T)`` of the impulse. The run of window ``k`` starts at a turn ``z`` in
the gap before the window, and from ``z`` to ``t_a`` it takes no impulse: ``u`` falls at exactly
``f_fw`` while ``|v|`` climbs from 0 to at least ``x_k`` at rate at most ``f_u``, so
``u_z >= (1 + f_fw/f_u) x_k``. With ``C <= (x_k + b P_k) P_k``,
``V = sum C / (f_fw T) <= sum p_k x_k + c sum p_k^2``, ``c = b f_fw T``, ``b = beta/(2 alpha)``.
(n = 1) ``x_1 >= V - c``.
(n >= 2) The turns lie in different gaps, so a window (with ``|v| >= u`` at its ``t_a`` and
``t_b``) separates any two of their stretches. Let window ``m`` have the largest ``x_m = U``, its
share ``q = p_m > 0``, ``R = 1 - q > 0``, and ``y = sum_(k != m) p_k x_k / R``. ``u`` rises only
inside windows, by at most ``2 b`` times their impulse, so from any window to window ``m`` it
rises by at most ``2 c R``: ``x_k >= U - 2 c R``, hence ``y >= U - 2 c R``, and ``y <= U``.
Cauchy-Schwarz with ``sum_(k != m) p_k^2 <= R^2`` gives ``sum_(k != m) x_k^2 >= y^2``, and
``V <= q U + R y + c (q^2 + R^2)`` reads ``V - c <= q U + R y - 2 c q R``. If ``y < V - c``
this gives ``q U > q (V - c) + 2 c q R``, so ``y >= U - 2 c R > V - c``, a contradiction:
``U >= y >= V - c`` and ``sum_k x_k^2 >= U^2 + y^2 >= 2 (V - c)_+^2``. At least two runs
take impulse wherever ``V`` exceeds the one-window case of the impulse-windows bound. With
``W = f_fw X + alpha sum b_i`` (half the work), ``V = X/T`` and
``k_t = f_u (1 + f_fw/f_u)^2 / (f_u^2 - f_fw^2) = (f_u + f_fw) / (f_u (f_u - f_fw))``:
``P_u >= f_fw/T + (alpha/T)(E/X - 1 + k_t area(X/T)/X)_+`` with ``area(V) = (V - c)_+^2``,
twice that above the one-window speed, and ``X <= T V_max``. On each of the two ranges of
``X`` the function is convex (``(X/T - c)_+^2/X`` is), so its least value is its stationary
point clipped to the range
(``T sqrt((E + j k_t c^2)/(j k_t))`` with ``j`` turns).

*The turns bound* (:func:`speed_bound_turns`). Let ``B = {u > |v|}``, the times at which both
blocks slide forward (``x_1' = u - v > 0`` and ``x_2' = u + v > 0``, and conversely). On ``B``
both friction forces are ``f_fw``: ``u' = -f_fw`` and ``v' = f``, so ``|v'| <= f_u``. Off ``B``,
``u' <= beta`` (the anisotropy bound's first step). (a) ``u`` returns:
``0 = int u' <= -f_fw |B| + beta (T - |B|)``, so ``|B| <= b* = beta T / alpha``. (b) Let
``m = min u`` (``>= 0``), reached at ``t1``; over the period from ``t1``,
``u(t) <= m + beta |[t1, t] \ B| - f_fw |[t1, t] & B| <= m + beta s - alpha (s - (T - |B|))_+``
(``s = t - t1``; the ``B`` time placed last is the worst case), so
``V <= m + beta T / 2 - alpha |B|^2 / (2 T)``. (c) ``A = {|v| < m}`` lies in ``B``; it is not
the whole period (``u`` would fall throughout), and it holds the times ``t_a`` and ``t_b`` of the
largest and least ``d`` (``v = 0`` there), ``E`` apart in ``d``. On ``A``, ``|v'| <= f_u``, so the
component of ``A`` around a zero of ``v`` reaches ``m / f_u`` to each side. Either the components
of ``t_a`` and ``t_b`` differ, ``|A| >= 4 m / f_u``, or one component holds the arc between
them, on which ``|d'| = 2 |v| < 2 m``, so ``|A| >= E / (2 m) + 2 m / f_u``. Hence
``|B| >= l(m) = min(4 m / f_u, E / (2 m) + 2 m / f_u)``. (d) ``l`` increases with ``m`` and
``l(m) <= |B| <= b*``; on that range ``phi(m) = m + beta T / 2 - alpha l(m)^2 / (2 T)`` has
``phi' >= 1 - 4 beta / f_u > 0`` (when ``f_u > 4 beta``), so ``V <= phi(m_max)`` with
``l(m_max) = b*``: ``V <= m_max + beta T f_fw / (2 alpha)``, ``m_max = f_u b* / 4`` when
``E >= f_u b*^2 / 4`` and ``(b* f_u + sqrt(b*^2 f_u^2 - 4 E f_u)) / 4`` below. Linear in ``beta``
near isotropy, with the constant ``T (f_u / 2 + f_fw) / (2 alpha)`` against
``T (1/2 + kappa / alpha)`` of the anisotropy bound; the half-wave square force ``+-f_u``
reaches ``beta T f_u / (4 alpha)``. (e) The turns are apart: ``d`` moves by ``E`` between
``t_a`` and ``t_b`` on either arc, so each arc lasts at least ``S = sqrt(E / kappa)`` (the
argument of :func:`max_excursion`). Above ``E = f_u b*^2 / 8`` the two components of (c) are
distinct (one component would need ``E / (2 m) + 2 m / f_u <= b*``), so write
``u' = beta - alpha sigma`` (``sigma`` of the anisotropy bound, in ``[0, 1]``, ``= 1`` on ``B``,
``int sigma = b*``): ``V = m + beta T / 2 - (alpha / T) int_0^T sigma(t1 + r) (T - r) dr``. The
earlier turn's core (``sigma = 1`` on ``2 m / f_u`` around it) ends at least ``S`` before the
period does, and the rest of ``sigma``'s mass, ``b* - c`` with ``c = 2 m / f_u``, weighs at
least ``(b* - c)^2 / 2`` placed last: ``V <= f_u c / 2 + beta T / 2 - (alpha / T)(c S + c^2 / 2
+ (b* - c)^2 / 2)``, concave in ``c``, maximised over ``0 <= c <= b* / 2``; the bound is the
least of this and (d). Neither grows with ``E``, so for ``E <= L``
:func:`speed_bound_turns_at_most` takes the largest value over every ``E <= L`` of the least
of it and :func:`speed_bound_all` (which grows with ``E``).

*The impulse-windows bound* (:func:`speed_bound_windows`). Take the runs of the per-lobe
inequalities above (maximal intervals where ``v`` keeps a weak sign), each with its impulse ``P
= int rho`` and ``C = int u rho`` (``V = sum C / (f_fw T)``, ``sum P = f_fw T``), and call a
run's *window* ``[t_a, t_b]``, from its first to its last instant of impulse. With ``b = beta/(2
alpha)``, ``c = beta/alpha`` and the per-lobe facts (1)-(3): (i) ``C <= (u_a + b P) P`` and
``u_b = u_a + c P - f_fw g'`` with ``g' = D - P/alpha >= 0``. Outside the windows ``rho = 0``:
both friction forces are ``f_fw``, so ``u' = -f_fw`` and ``v' = f``. Number the runs that take
impulse ``k = 1 .. n`` in the period's (cyclic) order and let the *gap* ``g_k`` run from ``t_b``
of window ``k`` to ``t_a`` of window ``k + 1``: (ii) ``u_a(k+1) = u_b(k) - f_fw g_k``; (iii) run
``k`` ends inside the gap, where ``v`` vanishes, and ``|v| >= u`` at ``t_b`` and ``t_a``
(per-lobe fact (b)) while ``|v'| <= f_u``: ``u_b(k) + u_a(k+1) <= f_u g_k``. ``u`` returns, so
``sum (g' + g) = c T``.
(n >= 2) Bound ``sum P_k (u_a(k) + b P_k)`` under (i)-(iii). Merging two neighbouring windows
(the gap between them becomes slack of the merged window, which keeps ``u_a(k)`` and takes ``P_k
+ P_(k+1)``) drops one constraint (iii) and raises the objective by ``P_(k+1) (u_a(k) + c P_k -
u_a(k+1)) >= 0`` (``u_a(k+1) <= u_b(k) <= u_a(k) + c P_k``): ``n = 2`` is the worst case. There,
moving a window's slack ``g'`` into the gap after it keeps both ``u_a`` and loosens (iii) (its
left side grows by ``f_fw delta``, its right by ``f_u delta``), so ``g' = 0``. With ``x =
u_a(1)``, ``P_1 = s f_fw T``, ``g_1 = gamma`` and ``g_2 = c T - gamma``, (iii) reads ``x <= (f_u
+ f_fw) gamma / 2 - c s f_fw T`` and ``x <= (f_u - f_fw)(c T - gamma) / 2``, and ``V <= x - f_fw
(1 - s) gamma + b f_fw T``. Their combination with weights ``lambda = (f_u + f_fw (1 - 2 s)) /
(2 f_u)`` (in ``[0, 1]``) and ``1 - lambda`` removes ``gamma``: ``V <= c T ((f_u - f_fw)^2 / 2 -
2 f_fw^2 s (1 - s)) / (2 f_u) + c T f_fw / 2 <= T beta (f_u^2 + f_fw^2) / (4 alpha f_u)``
(:func:`wormsym.optimize.symbolic.speed_bound_windows` checks the identity).
(n = 1) One run takes all the impulse; the others (at least one) take none, so ``v' = f`` on
them and each moves ``d`` by at most ``f_u tau^2 / 2``; they hold every run of the other sign,
whose moves add up to the impulse run's ``e >= 2 C / alpha`` (per-lobe fact (2)), so ``C <=
alpha f_u tau_0^2 / 4`` for their total time ``tau_0 <= T - D - u_a / f_u <= c T - u_a / f_u``
(the impulse run's head lasts at least ``u_a / f_u``; ``D >= P / alpha = f_fw T / alpha``). With
``C <= (u_a + b f_fw T) f_fw T``: ``V <= min(u_a + b f_fw T, alpha f_u (c T - u_a / f_u)^2 / (4
f_fw T))``, at most its value where the two meet (the first grows with ``u_a``, the second
falls). (``n = 0`` is impossible: ``sum P = f_fw T > 0``.) The bound is the larger of the two
cases, for every excursion; it is linear in ``beta``. The relay gait with full pump ``c = f_bw``
and relay force ``f_u`` reaches ``f_u T beta / (4 alpha)``, so where the first case is the
larger the bound is within the factor ``1 + (f_fw / f_u)^2`` of it.

*The windows bound with the excursion* (:func:`speed_bound_windows_split`). For a gait
with ``E = L``. Cut the period at ``t_min`` and ``t_max``, where ``d`` is least and largest
(zeros of ``v``; split the runs there), into the rise stretch from ``t_min`` to ``t_max`` and
the fall stretch, with impulses ``Q_1 = s F`` and ``Q_2 = (1 - s) F`` (``F = f_fw T``). Every
run, so every window, lies in one stretch. The facts (i)-(iii) of the impulse-windows bound
hold for the runs so cut: (iii) needs only a zero of ``v`` in each gap, and where a cut falls
while impulse is taken the gap has length 0 and ``u = 0`` there (``u <= |v| = 0``, per-lobe fact
(b)), so (iii) holds with both sides 0. A stretch lasts its impulse time ``Q_j / alpha``
plus its slack ``sigma_j = int (1 - rho / alpha) dt >= 0`` (``rho <= alpha``), and
``sigma_1 + sigma_2 = T - F / alpha = c T``. On each stretch ``d`` moves by ``L`` with ``v = 0``
at both ends, so ``L <= A(Q_j / alpha + sigma_j, Q_j)`` (:func:`swing_area`, the largest
excursion with the impulse). ``A`` grows in both arguments: its integrand
``min(f_u t, f_u s + min(P, alpha s))`` (``s = tau - t``) does not fall as ``tau`` or ``P``
grows, and its range ``[0, tau]`` grows with ``tau``. So ``s`` lies in the set ``S_L``
of shares for which one ``sigma_1`` in ``[0, c T]`` meets both; ``S_L`` is symmetric
(``s <-> 1 - s``, ``sigma_1 <-> c T - sigma_1``). Let ``s_lo <= inf S_L``. If ``s_lo > 0``, both
stretches take impulse, so at least two runs do (the case of one window is out), and the
windows bound's merging of neighbouring windows, done *within* each stretch, leaves two
windows with the shares ``s`` and ``1 - s``: its two-window case at that ``s``,
``V <= T beta (f_u^2 + f_fw^2) / (4 alpha f_u) - (c T f_fw^2 / f_u) s (1 - s)``
(:func:`wormsym.optimize.symbolic.speed_bound_windows_share` checks it for every ``s``), is largest
at ``s = s_lo``. To find ``s_lo``: the least slack ``sigma_2*(s)`` with which the fall stretch
reaches ``L`` grows with ``s``, so a cell ``[s_0, s_1]`` of ``[0, 1/2]`` holds no share of
``S_L`` if the fall stretch misses ``L`` with all the slack at ``s_0``, or if
``A(s_1 F / alpha + c T - sigma_2*(s_0), s_1 F) < L`` (``sigma_2*(s_0)`` taken from below by
bisection, every comparison with a relative margin of ``1e-12``); ``s_lo`` is the left end of
the first cell not ruled out. With ``s_lo = 0`` the bound is :func:`speed_bound_windows`.
Only ``E = L``: ``S_L`` widens as ``L`` falls, to all of ``[0, 1]``.

*Energy floor* (:func:`energy_floor`, :func:`wormsym.derive.optimal.problem2`):
``P_u >= f_fw / T``, with equality iff no block slides backward.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

__all__ = [
    "kappa",
    "max_excursion",
    "excursion_limit",
    "swing_area",
    "speed_bound",
    "speed_bound_period",
    "speed_bound_all",
    "speed_bound_swings",
    "speed_bound_slow_u",
    "chain_kappas",
    "speed_bound_chain",
    "speed_bound_anisotropy",
    "energy_bound_speed",
    "energy_bound_turns",
    "speed_bound_turns",
    "speed_bound_turns_at_most",
    "speed_bound_closed",
    "speed_bound_windows",
    "windows_split_share",
    "speed_bound_windows_split",
    "two_window_case",
    "impulse_mean",
    "energy_floor",
    "v_max",
    "velocity_bound",
]


def kappa(f_bw: float, f_fw: float, f_u: float) -> float:
    """``kappa = 1 / (1/f_u + 1/(f_u + alpha))``: peak ``|v|`` per unit swing time.

    Parameters
    ----------
    f_bw, f_fw, f_u : float
        Friction coefficients and the actuator bound.

    Returns
    -------
    float
    """
    alpha = (f_fw + f_bw) / 2
    return 1.0 / (1.0 / f_u + 1.0 / (f_u + alpha))


def max_excursion(T: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``kappa T^2 / 4``: no periodic gait with ``|f| <= f_u`` reaches a larger ``E(T)``."""
    return kappa(f_bw, f_fw, f_u) * T * T / 4


def swing_area(tau, P, f_u: float, alpha: float):
    """``A(tau, P)``: the largest monotone move of ``d`` on a stretch that takes impulse ``P``.

    The stretch is ``tau`` long (module docstring, *largest excursion with the impulse*).

    Parameters
    ----------
    tau, P : array_like
        Stretch lengths and impulses (broadcast together).
    f_u, alpha : float
        The actuator bound and ``(f_fw + f_bw)/2``.

    Returns
    -------
    numpy.ndarray
        ``A(T/2, f_fw T/2)`` is the value of :func:`excursion_limit`'s objective at the even
        split, at most the limit.
    """
    import numpy as np

    tau, P = np.broadcast_arrays(np.asarray(tau, dtype=float), np.asarray(P, dtype=float))
    k = 1.0 / (1.0 / f_u + 1.0 / (f_u + alpha))
    s0 = P / alpha
    ts = (f_u * tau + P) / (2 * f_u)  # where f_u t meets f_u s + P
    ss = tau - ts
    late = f_u * tau - P >= 2 * f_u * P / alpha  # the crossing lies on the f_u s + P piece
    area = np.where(
        late,
        f_u * ts**2 / 2 + (f_u + alpha) * s0**2 / 2 + f_u * (ss**2 - s0**2) / 2 + P * (ss - s0),
        k * tau**2 / 2,
    )
    return 2 * np.where(tau > 0, area, 0.0)


def excursion_limit(T: float, f_bw: float, f_fw: float, f_u: float, n_grid: int = 1 << 14) -> float:
    """An upper bound on the excursion ``E(T)`` of every periodic gait with ``|f| <= f_u``.

    ``max over (tau_1, P_1) of min(A(tau_1, P_1), A(T - tau_1, f_fw T - P_1))`` (module
    docstring, *largest excursion with the impulse*): for each cell ``[t_i, t_i+1]`` of
    ``tau_1`` the value at ``(t_i+1, .)`` against ``(T - t_i, .)`` (``A`` grows in ``tau``), the
    ``P_1`` split by bisection on the crossing, bounded by the bracket's corners. Never above
    :func:`max_excursion`.

    Parameters
    ----------
    T : float
        Period.
    f_bw, f_fw, f_u : float
        Friction coefficients and the actuator bound.
    n_grid : int
        Cells of ``tau_1`` in ``[0, T]``.

    Returns
    -------
    float
    """
    return _excursion_limit(float(T), float(f_bw), float(f_fw), float(f_u), int(n_grid))


@functools.lru_cache(maxsize=64)
def _excursion_limit(T: float, f_bw: float, f_fw: float, f_u: float, n_grid: int) -> float:
    import numpy as np

    alpha = (f_fw + f_bw) / 2
    Pt = f_fw * T
    t = np.arange(n_grid + 1) * (T / n_grid)
    hi_t, lo_t = t[1:], T - t[:-1]  # the cell's own stretch at its top, the other's at its top
    lo = np.zeros(n_grid)
    hi = np.full(n_grid, Pt)
    for _ in range(60):  # A(hi_t, P) grows, A(lo_t, Pt - P) falls in P: bisect their crossing
        mid = (lo + hi) / 2
        up = swing_area(hi_t, mid, f_u, alpha) < swing_area(lo_t, Pt - mid, f_u, alpha)
        lo, hi = np.where(up, mid, lo), np.where(up, hi, mid)
    # on [lo, hi] the min is at most min(A(hi_t, hi), A(lo_t, Pt - lo)); left of lo it is at
    # most A(hi_t, lo) < A(lo_t, Pt - lo), right of hi at most A(lo_t, Pt - hi)
    cell = np.minimum(swing_area(hi_t, hi, f_u, alpha), swing_area(lo_t, Pt - lo, f_u, alpha))
    return min(float(cell.max()), max_excursion(T, f_bw, f_fw, f_u))


def v_max(L: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``sqrt(kappa L)``: ``|v|`` never exceeds it on a periodic gait with ``E <= L``."""
    return math.sqrt(kappa(f_bw, f_fw, f_u) * L)


def speed_bound(L: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """Upper bound on ``V`` for every periodic gait with ``E(T) <= L`` (module docstring).

    Closed form (:func:`wormsym.optimize.symbolic.speed_bound`): with
    ``s1 = sqrt((1 - theta)/(1 + theta))``, ``theta = f_fw/alpha``,
    ``V <= sqrt(kappa L) (s1 + (pi/2 - 2 atan(s1) - 1 + s1) / theta)``.
    Independent of ``T``.
    """
    alpha = (f_fw + f_bw) / 2
    theta = f_fw / alpha
    s1 = math.sqrt((1 - theta) / (1 + theta))
    return v_max(L, f_bw, f_fw, f_u) * (s1 + (math.pi / 2 - 2 * math.atan(s1) - 1 + s1) / theta)


def speed_bound_period(T: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``kappa' T / (2 (1 + rho)^2)`` with ``kappa' = (f_u^2 - f_fw^2)/(2 f_u)``.

    ``V`` of every periodic gait is at most this, whatever its excursion (module docstring).
    """
    rho = f_fw / f_bw
    return (f_u * f_u - f_fw * f_fw) / (2 * f_u) * T / (2 * (1 + rho) ** 2)


def speed_bound_swings(
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, n_grid: int = 1 << 15
) -> float:
    """Upper bound on ``V`` for every periodic gait with ``E(T) <= L``, its swings whole.

    The layer-cake bound with an integer number of swings per period (module docstring):
    ``(1/T) int_0^{sqrt(kappa L)} min(T, M(h)/theta) dh`` with
    ``M(h) = max_n min(n X(h), T - n h/kappa)``, ``X(h) = (L - h^2/kappa)/(2 h)``, returned as
    the left Riemann sum of its non-increasing integrand on ``n_grid`` cells (an upper bound).

    Parameters
    ----------
    T, L : float
        Period and excursion bound.
    f_bw, f_fw, f_u : float
        Friction coefficients and the actuator bound.
    n_grid : int
        Cells of the Riemann sum; the sum exceeds the integral by at most
        ``T sqrt(kappa L) / n_grid / T``.

    Returns
    -------
    float
        Never above :func:`speed_bound` (the real-``n`` relaxation).
    """
    import numpy as np

    theta = f_fw / ((f_fw + f_bw) / 2)
    _, M, dh = _swing_measure(T, L, f_bw, f_fw, f_u, n_grid)
    integrand = np.minimum(T, M / theta)
    value = float(integrand.sum() * dh / T)
    return min(value, speed_bound(L, f_bw, f_fw, f_u))


def _swing_measure(T: float, L: float, f_bw: float, f_fw: float, f_u: float, n_grid: int):
    """``(h, M(h), cell)``: the whole-swing bound on ``meas{|v| > h}`` at the cells' left ends.

    ``M(h) = max_n min(n X(h), T - n h/kappa)`` (module docstring), the maximum taken at the
    integers around the real maximiser ``T / (X + c)``; ``M(0) = T`` (a lobe of any length).
    """
    import numpy as np

    k = kappa(f_bw, f_fw, f_u)
    hm = math.sqrt(k * L)
    h = np.arange(n_grid) * (hm / n_grid)  # left ends of the cells
    hs = np.where(h > 0, h, 1.0)
    X = (L - h * h / k) / (2 * hs)  # (h = 0 is set apart below)
    c = h / k
    n_star = 2 * T * h / (L + h * h / k)  # the real maximiser T / (X + c)
    best = np.zeros_like(h)
    for n in (np.floor(n_star), np.floor(n_star) + 1):
        n = np.maximum(n, 1.0)
        best = np.maximum(best, np.minimum(n * X, T - n * c))
    return h, np.maximum(np.where(h == 0, T, best), 0.0), hm / n_grid


def speed_bound_slow_u(
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, n_grid: int = 1 << 15
) -> float:
    """Upper bound on ``V`` for every periodic gait with ``E(T) <= L``: ``u`` moves slowly.

    ``(1/T) int_0^{sqrt(kappa L)} min(T, M(h)/theta, T - (h - h*)_+ (1/beta + 1/f_fw)) dh``
    (module docstring, *speed bound with a slow centre of mass*), as the left Riemann sum of
    its non-increasing integrand on ``n_grid`` cells; ``h* = sup{h : M(h) >= theta T}``.

    Parameters
    ----------
    T, L : float
        Period and excursion bound.
    f_bw, f_fw, f_u : float
        Friction coefficients (``f_bw > f_fw``) and the actuator bound.
    n_grid : int
        Cells of the Riemann sum.

    Returns
    -------
    float
        Never above :func:`speed_bound_swings`.
    """
    import numpy as np

    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    theta = f_fw / alpha
    h, M, dh = _swing_measure(T, L, f_bw, f_fw, f_u, n_grid)
    below = np.nonzero(M < theta * T)[0]
    h_star = float(h[below[0]]) if len(below) else float(h[-1] + dh)  # an upper end
    if not beta > 0:  # isotropy: u cannot rise, so u = m and V <= h*
        return min(h_star, speed_bound_swings(T, L, f_bw, f_fw, f_u, n_grid))
    rate = 1 / beta + 1 / f_fw
    ramp = T - np.maximum(h - h_star, 0.0) * rate
    integrand = np.maximum(np.minimum(np.minimum(T, M / theta), ramp), 0.0)
    value = float(integrand.sum() * dh / T)
    return min(value, speed_bound_swings(T, L, f_bw, f_fw, f_u, n_grid))


def speed_bound_all(T: float, L: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """The proved speed bound: the least of the speed bounds.

    :func:`speed_bound`, :func:`speed_bound_swings`, :func:`speed_bound_slow_u`,
    :func:`speed_bound_period` and :func:`speed_bound_anisotropy`.
    """
    return min(
        speed_bound(L, f_bw, f_fw, f_u),
        speed_bound_swings(T, L, f_bw, f_fw, f_u),
        speed_bound_slow_u(T, L, f_bw, f_fw, f_u),
        speed_bound_period(T, f_bw, f_fw, f_u),
        speed_bound_anisotropy(T, f_bw, f_fw, f_u),
    )


def speed_bound_windows(T: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``V`` of every periodic gait is at most this, whatever its excursion (the windows bound).

    Two unit masses of one friction (module docstring, *the impulse-windows bound*, where
    it is proved): ``u`` is chained through the runs' impulse windows, it falls at exactly
    ``f_fw`` between them, and each turn of ``d`` between two windows takes a time that
    grows with ``u`` on both sides. The largest of two cases:

    - at least two runs take impulse: ``V <= T beta (f_u^2 + f_fw^2) / (4 alpha f_u)``, the
      relay gait's ``f_u T beta / (4 alpha)`` (full pump, relay force ``f_u``) times
      ``1 + (f_fw/f_u)^2``;
    - one run takes all of it: ``V <= max over u_a >= 0 of min(u_a + beta f_fw T/(2 alpha),
      alpha f_u (beta T/alpha - u_a/f_u)^2 / (4 f_fw T))``, the second from the excursion
      that the impulse-free runs must give back.

    Linear in ``beta = (f_bw - f_fw)/2`` as the anisotropy vanishes. ``inf`` without
    ``f_fw > 0``.

    Parameters
    ----------
    T : float
        The period.
    f_bw, f_fw, f_u : float
        The frictions and the actuator's bound (``f_u >= f_fw``).

    Returns
    -------
    float
    """
    if not (f_fw > 0 and f_u >= f_fw and T > 0):
        return math.inf
    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    return max(two_window_case(T, f_bw, f_fw, f_u, 0.0), _one_window(T, alpha, beta, f_fw, f_u))


def _one_window(T: float, alpha: float, beta: float, f_fw: float, f_u: float) -> float:
    """The windows bound's case of one run with impulse (module docstring)."""
    G, b = beta * T / alpha, beta / (2 * alpha)  # the time without impulse, C <= (u_a + b P) P
    top = alpha * f_u * G * G / (4 * f_fw * T)  # the second term at u_a = 0
    if b * f_fw * T >= top:
        return top
    # u_a + b f_fw T = alpha w^2 / (4 f_fw T f_u), w = f_u G - u_a: the positive root
    B, C0 = 2 * f_fw * T * f_u, 4 * f_fw * T * f_u * (f_u * G + b * f_fw * T)
    w = C0 / (B + math.sqrt(B * B + alpha * C0))
    if w >= f_u * G:
        return top
    return f_u * G - w + b * f_fw * T


#: cells of ``[0, 1/2]`` on which :func:`windows_split_share` rules out impulse shares, and
#: the bisection steps of the least slack (``c T / 2^64``: far below the cells' width)
SPLIT_CELLS, SPLIT_STEPS = 4096, 64
#: relative margin of :func:`windows_split_share`'s comparisons with ``L`` (round-off of ``A``)
SPLIT_MARGIN = 1e-12


@functools.lru_cache(maxsize=1024)
def windows_split_share(T: float, L: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``s_lo``: at most the least share of the impulse of either stretch of ``d`` at ``E = L``.

    Module docstring, *the windows bound with the excursion*: the rise stretch (from ``d``'s
    least to its largest value) and the fall stretch each move ``d`` by ``L`` with their share
    of the impulse ``f_fw T`` and of the slack ``c T``, ``c = beta/alpha``; every share of
    ``S_L`` (the shares for which both can) is at least this, and at most ``1 - s_lo``.

    Returns
    -------
    float
        In ``[0, 1/2]``; ``1/2`` also where no share is left (no gait has ``E = L``), 0
        without ``f_fw > 0``.
    """
    import numpy as np

    if not (f_fw > 0 and f_u >= f_fw and T > 0 and L > 0 and f_bw > f_fw):
        return 0.0
    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    F, cT = f_fw * T, beta * T / alpha
    reach = L * (1 - SPLIT_MARGIN)  # a computed A below this is below L

    def area(tau, Q):
        return swing_area(tau, Q, f_u, alpha)

    if float(area(cT, 0.0)) >= L * (1 + SPLIT_MARGIN):
        return 0.0  # a stretch without impulse reaches L in the slack alone: no share ruled out

    edges = np.linspace(0.0, 0.5, SPLIT_CELLS + 1)
    s0, s1 = edges[:-1], edges[1:]
    Q2 = (1 - s0) * F  # the fall stretch's impulse at the cell's left end (its most)
    misses = area(Q2 / alpha + cT, Q2) < reach  # even with all the slack
    # sigma_2*(s0) from below: lo keeps area < reach (so lo < sigma_2*), hi keeps area >= reach
    lo, hi = np.zeros_like(s0), np.full_like(s0, cT)
    at_zero = area(Q2 / alpha, Q2) >= reach
    for _ in range(SPLIT_STEPS):
        mid = (lo + hi) / 2
        up = area(Q2 / alpha + mid, Q2) >= reach
        hi, lo = np.where(up, mid, hi), np.where(up, lo, mid)
    lo = np.where(at_zero, 0.0, lo)
    Q1 = s1 * F
    first_misses = area(Q1 / alpha + np.maximum(cT - lo, 0.0), Q1) < reach
    out = misses | first_misses
    keep = np.nonzero(~out)[0]
    return float(s0[keep[0]]) if len(keep) else 0.5


def speed_bound_windows_split(T: float, L: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """The windows bound at ``E = L``: each stretch of ``d`` needs its share of the impulse.

    Module docstring, *the windows bound with the excursion*, where it is proved: with
    ``s_lo = windows_split_share(...) > 0`` every gait with ``E = L`` has two windows with
    shares in ``[s_lo, 1 - s_lo]``, and ``V <= T beta (f_u^2 + f_fw^2) / (4 alpha f_u) - (beta T
    f_fw^2 / (alpha f_u)) s_lo (1 - s_lo)``: between :func:`speed_bound_windows` (``s_lo = 0``,
    returned as it is) and the relay gait's ``f_u T beta / (4 alpha)`` (``s_lo = 1/2``). At
    ``f_fw/f_bw = 0.5``, ``f_u = 5 f_bw``, ``T = 10``, ``L = 43.46`` it is ``4.1917`` against
    ``4.2083`` and the relay gait's ``4.1667``.

    Parameters
    ----------
    T, L : float
        The period and the excursion ``E = L``.
    f_bw, f_fw, f_u : float
        The frictions and the actuator's bound.

    Returns
    -------
    float
    """
    windows = speed_bound_windows(T, f_bw, f_fw, f_u)
    s = windows_split_share(float(T), float(L), float(f_bw), float(f_fw), float(f_u))
    if not s > 0:
        return windows
    return min(windows, two_window_case(T, f_bw, f_fw, f_u, s))


def two_window_case(T: float, f_bw: float, f_fw: float, f_u: float, s: float) -> float:
    """The impulse-windows bound's two-window case at the shares ``s`` and ``1 - s``.

    ``T beta (f_u^2 + f_fw^2) / (4 alpha f_u) - (beta T / alpha) f_fw^2 s (1 - s) / f_u``
    (:func:`wormsym.optimize.symbolic.speed_bound_windows_share`, checked identically).
    """
    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    lead = T * beta * (f_u * f_u + f_fw * f_fw) / (4 * alpha * f_u)
    return lead - (beta * T / alpha) * f_fw * f_fw / f_u * s * (1 - s)


def impulse_mean(t0, t1, u0, u1, f_fw: float) -> tuple[float, float]:
    """``(int rho dt, int u rho dt / (f_fw T))`` of a motion whose ``u`` is linear on pieces.

    ``rho = u' + f_fw`` (module docstring, *impulse identity*): on a periodic motion the
    first is ``f_fw T`` and the second is the mean speed ``V``.

    Parameters
    ----------
    t0, t1 : array_like
        Start and end of each piece (``u`` linear on each: piecewise-constant forces).
    u0, u1 : array_like
        ``u = (x1' + x2')/2`` at the start and the end of each piece.
    f_fw : float
        Forward friction.

    Returns
    -------
    tuple of float
    """
    import numpy as np

    t0, t1, u0, u1 = (np.asarray(a, dtype=float) for a in (t0, t1, u0, u1))
    dt = t1 - t0
    keep = dt > 0
    rho = (u1[keep] - u0[keep]) / dt[keep] + f_fw
    total = float(np.sum(rho * dt[keep]))
    T = float(np.sum(dt))
    weighted = float(np.sum(rho * (u0[keep] + u1[keep]) / 2 * dt[keep]))
    return total, weighted / (f_fw * T)


def energy_floor(T: float, f_fw: float) -> float:
    """``f_fw / T``: ``P_u`` of every periodic gait is at least this (``eqn_P_U``)."""
    return f_fw / T


def velocity_bound(T: float, L: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``2 sqrt(kappa L) + f_bw T``: no block of a periodic gait with ``E <= L`` is faster.

    Proof: some block is not sliding forward at some time ``t*`` (else ``u' = -f_fw`` all
    period and ``u`` does not return); there ``u <= |v| <= sqrt(kappa L)`` (:func:`v_max`),
    and ``u' <= f_bw`` (every friction force is ``>= -f_bw``), so
    ``u <= sqrt(kappa L) + f_bw T`` all period. Likewise some block is not sliding backward
    at some time (else ``u' = f_bw`` all period), so ``u >= -sqrt(kappa L) - f_fw T``. Hence
    ``|x_i'| = |u +- v| <= 2 sqrt(kappa L) + f_bw T``.
    """
    return 2 * v_max(L, f_bw, f_fw, f_u) + f_bw * T


def chain_kappas(
    masses: Sequence[float], f_fw: Sequence[float], f_u: Sequence[float]
) -> list[float]:
    """Per block, ``kappa'_i = (g_i^2 - f_fw,i^2)/(2 g_i m_i)`` (0 when ``g_i <= f_fw,i``).

    ``g_i`` is the sum of the bounds ``f_u,k`` of the actuators at block ``i`` (actuator ``k``
    joins blocks ``k`` and ``k+1``): a block sliding forward accelerates at most at
    ``(g_i - f_fw,i)/m_i`` and decelerates at most at ``(g_i + f_fw,i)/m_i``.

    Parameters
    ----------
    masses, f_fw : sequence of float
        Per block (``N`` each).
    f_u : sequence of float
        Per actuator (``N - 1``).

    Returns
    -------
    list of float
    """
    n = len(masses)
    if len(f_fw) != n or len(f_u) != n - 1:
        raise ValueError(f"{n} blocks need {n} friction values and {n - 1} actuator bounds")
    out = []
    for i in range(n):
        g = (f_u[i - 1] if i > 0 else 0.0) + (f_u[i] if i < n - 1 else 0.0)
        f = f_fw[i]
        out.append((g * g - f * f) / (2 * g * masses[i]) if g > f else 0.0)
    return out


def speed_bound_chain(
    T: float,
    masses: Sequence[float],
    f_fw: Sequence[float],
    f_bw: Sequence[float],
    f_u: Sequence[float],
) -> float:
    """Upper bound on ``V`` of every periodic gait of an N-block crawler (module docstring).

    ``X*/T`` with ``X*`` the root of ``sum_i c_i (T - sqrt(2 X / kappa'_i))_+ = T sum_i f_fw,i``
    (``c_i = f_fw,i + f_bw,i``, ``kappa'_i`` from :func:`chain_kappas`), solved exactly: with
    ``y = sqrt(2 X)`` the left side is piecewise linear in ``y``. It uses the masses, the
    friction, the force bounds and the period, not the excursion; springs and dampers are
    not covered. For two unit masses of one friction it equals :func:`speed_bound_period`.

    Parameters
    ----------
    T : float
        Period.
    masses, f_fw, f_bw : sequence of float
        Per block; frictionless blocks (``f_fw = f_bw = 0``) take no part.
    f_u : sequence of float
        Per actuator (``N - 1``), ``> 0``.

    Returns
    -------
    float
        ``inf`` when no block has friction (momentum is then conserved: no bound).
    """
    ks = chain_kappas(masses, f_fw, f_u)
    need = T * sum(f_fw)
    terms = [(f + b, k) for f, b, k in zip(f_fw, f_bw, ks, strict=True) if f + b > 0]
    if need <= 0:
        return math.inf
    # breakpoints y_i = T sqrt(kappa'_i), where block i's term reaches 0; scan from the top
    active = sorted((t for t in terms if t[1] > 0), key=lambda t: -t[1])
    y = 0.0
    for m in range(len(active), 0, -1):
        act = active[:m]
        num = T * sum(c for c, _ in act) - need
        den = sum(c / math.sqrt(k) for c, k in act)
        if num <= 0:
            continue
        y = num / den
        if y <= T * math.sqrt(act[-1][1]):  # every block of ``act`` still active at y
            break
    else:
        y = 0.0
    return y * y / 2 / T


def speed_bound_anisotropy(T: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``beta T (1/2 + kappa/alpha)``: ``V`` of every periodic gait is at most this.

    Two unit masses of one friction (module docstring, *the anisotropy bound*). Linear in
    ``beta = (f_bw - f_fw)/2``: it vanishes at isotropy.
    """
    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    return beta * T * (0.5 + kappa(f_bw, f_fw, f_u) / alpha)


def energy_bound_speed(T: float, E: float, f_bw: float, f_fw: float, V_max: float) -> float:
    """``f_fw/T + (alpha/T)(E/(T V_max) - 1)_+``: ``P_u`` of every periodic gait is at least this.

    Two unit masses of one friction, excursion ``E``, and ``V <= V_max`` a proved speed
    bound (module docstring, *energy from the anisotropy bound*); never below
    :func:`energy_floor`.
    """
    alpha = (f_fw + f_bw) / 2
    if not V_max > 0:
        return math.inf
    return f_fw / T + alpha / T * max(0.0, E / (T * V_max) - 1.0)


def energy_bound_turns(
    T: float, E: float, f_bw: float, f_fw: float, f_u: float, V_max: float
) -> float:  # fmt: skip
    """``P_u`` of every periodic gait of excursion ``E`` with ``V <= V_max`` is at least this.

    Two unit masses of one friction (module docstring, *energy from the turns*): the
    backward sliding is at least ``E - X`` plus the time integral of ``min(x_1', x_2')``
    while both blocks slide forward. Around the turn that starts the run of an impulse
    window with ``u_a = x`` that integral is at least ``k_t x^2`` with ``k_t = (f_u + f_fw) /
    (f_u (f_u - f_fw))`` (the turn's ``u`` is at least ``(1 + f_fw/f_u) x``), and the windows'
    ``x`` have ``sum x^2 >= area(V)``: ``(V - c)_+^2``, ``c = beta f_fw T/(2 alpha)``, or twice
    that above the one-window case of :func:`speed_bound_windows`, where at least two runs
    take impulse. So ``P_u >= f_fw/T + (alpha/T) min over 0 < X <= T V_max of
    (E/X - 1 + k_t area(X/T)/X)_+``,
    in closed form on each of the two ranges of ``X`` (convex on each). Never below
    :func:`energy_bound_speed` with the same ``V_max``.

    Parameters
    ----------
    T, E : float
        The period and the gait's excursion.
    f_bw, f_fw, f_u : float
        The frictions and the actuator's bound (``f_u > f_fw``).
    V_max : float
        A proved bound on ``V`` of these gaits.

    Returns
    -------
    float
    """
    if not (V_max > 0 and f_fw > 0 and f_u > f_fw):
        return math.inf if not V_max > 0 else energy_bound_speed(T, E, f_bw, f_fw, V_max)
    if not E > 0:  # no excursion: the floor (and no stationary point to clip)
        return f_fw / T
    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    c0 = beta / (2 * alpha) * f_fw * T  # the speed a single window reaches at u_a = 0
    kt = (f_u + f_fw) / (f_u * (f_u - f_fw))  # area of min(x_1', x_2') per u_a^2 at a turn
    X_max = T * V_max
    X_one = T * _one_window(T, alpha, beta, f_fw, f_u)  # faster: two runs take impulse

    def h(X: float, turns: int) -> float:
        return E / X - 1 + kt * turns * max(X / T - c0, 0.0) ** 2 / X

    def least(turns: int, lo: float, hi: float) -> float:
        # h is convex in X: its stationary point (past c0 T) clipped to [lo, hi]
        X = T * math.sqrt((E + turns * kt * c0 * c0) / (turns * kt))
        return h(min(max(X, lo), hi), turns)

    best = least(1, 0.0, min(X_one, X_max)) if X_one > 0 else math.inf
    if X_one < X_max:
        best = min(best, least(2, X_one, X_max))
    return f_fw / T + alpha / T * max(0.0, best)


def speed_bound_turns(T: float, E: float, f_bw: float, f_fw: float, f_u: float) -> float:
    """``V`` of every periodic gait of excursion ``E`` is at most this (the turns bound).

    Two unit masses of one friction (module docstring, *the turns bound*): the centre of mass
    slows down at every turn of ``d``, where both blocks slide forward, for a time that grows
    with its least speed, and the anisotropy pays for that time; above
    ``E = f_u b*^2 / 8`` the two turns are also at least ``sqrt(E / kappa)`` apart, which
    spreads that time over the period. ``inf`` (no bound from this argument) unless
    ``f_u > 2 (f_bw - f_fw)`` and ``f_fw > 0``. It does not increase with ``E``: for
    ``E <= L`` use :func:`speed_bound_turns_at_most`.

    Parameters
    ----------
    T, E : float
        The period and the gait's excursion ``E(T)`` (``>= 0``).
    f_bw, f_fw, f_u : float
        The frictions and the actuator's bound.

    Returns
    -------
    float
    """
    alpha, beta = (f_fw + f_bw) / 2, (f_bw - f_fw) / 2
    if not (f_fw > 0 and f_u > 4 * beta):
        return math.inf
    b = beta * T / alpha
    if E >= f_u * b * b / 4:
        m = f_u * b / 4
    else:
        m = (b * f_u + math.sqrt(max(b * b * f_u * f_u - 4 * E * f_u, 0.0))) / 4
    first = m + beta * T * f_fw / (2 * alpha)
    if E <= f_u * b * b / 8:  # the turns' zones may be one: only the first argument
        return first
    S = math.sqrt(E / kappa(f_bw, f_fw, f_u))  # the least time between the two turns
    c = min(max((f_u * T / (2 * alpha) - S + b) / 2, 0.0), b / 2)  # the concave maximum
    spread = f_u * c / 2 + beta * T / 2 - alpha / T * (c * S + c * c - b * c + b * b / 2)
    return min(first, spread)


#: cells of each level, and levels, of the search in :func:`speed_bound_turns_at_most`
TURNS_GRID = (16, 3)


def speed_bound_turns_at_most(
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, grid: tuple[int, int] = TURNS_GRID
) -> float:
    """``V`` of every periodic gait with ``E <= L`` is at most this.

    The largest, over ``0 < E <= L``, of ``min(speed_bound_all(E), falls(E))`` with
    ``falls = min(speed_bound_turns, speed_bound_windows_split)``, bounded from above: the first
    grows with ``E``; the turns bound does not, and the split bound at ``E_k`` bounds every gait
    with ``E >= E_k`` (its set of impulse shares only shrinks as ``E`` grows), so on a cell
    ``[E_k, E_(k+1)]`` their least is at most ``min(speed_bound_all(E_(k+1)), falls(E_k))``,
    and the largest of these over equal cells is at the first cell where the first reaches
    the second (found by bisection). ``grid = (n, levels)``: ``n`` cells, then the search
    again on the two cells around that one, ``levels`` times; each level's largest value
    bounds the whole range (to the left of its cell the growing bounds at its left end, to
    the right ``falls`` at its right end bound every gait). Never above
    :func:`speed_bound_all` at ``L``.
    """
    top = speed_bound_all(T, L, f_bw, f_fw, f_u)
    if not math.isfinite(speed_bound_turns(T, L, f_bw, f_fw, f_u)):
        return top
    n, levels = grid
    a, z = 0.0, L
    best = top
    for _ in range(levels):
        edges = [a + (z - a) * k / n for k in range(n)] + [z]

        def grows(k: int, edges: list[float] = edges) -> float:  # at the cell's upper end
            return speed_bound_all(T, edges[k + 1], f_bw, f_fw, f_u)

        def falls(k: int, edges: list[float] = edges) -> float:  # at the cell's lower end
            E = edges[k]
            return min(speed_bound_turns(T, E, f_bw, f_fw, f_u),
                       speed_bound_windows_split(T, E, f_bw, f_fw, f_u))  # fmt: skip

        # grows(k) - falls(k) does not decrease with k: the first cell where it is >= 0
        lo, hi = 0, n
        while lo < hi:
            mid = (lo + hi) // 2
            if grows(mid) >= falls(mid):
                hi = mid
            else:
                lo = mid + 1
        level = max(falls(lo) if lo < n else 0.0, grows(lo - 1) if lo > 0 else 0.0)
        best = min(best, level)
        a, z = edges[max(lo - 1, 0)], edges[min(lo + 1, n)]
    return min(best, top)


def speed_bound_closed(
    T: float, L: float, f_bw: float, f_fw: float, f_u: float, excursion: str = "equal"
) -> float:
    """The least of the closed-form speed bounds of the speed problem: ``E = L`` or ``E <= L``.

    ``E = L``: the least of :func:`speed_bound_all`, :func:`speed_bound_turns` and
    :func:`speed_bound_windows_split` at ``L``; ``E <= L``: :func:`speed_bound_turns_at_most`;
    both with :func:`speed_bound_windows` (it holds for every excursion). The verdicts use
    the least of this and the per-lobe bound,
    :func:`wormsym.optimize.lobe_bound.speed_bound_problem`.
    """
    if excursion == "equal":  # the split bound is never above speed_bound_windows
        turns = speed_bound_turns(T, L, f_bw, f_fw, f_u)
        split = speed_bound_windows_split(T, L, f_bw, f_fw, f_u)
        return min(speed_bound_all(T, L, f_bw, f_fw, f_u), turns, split)
    windows = speed_bound_windows(T, f_bw, f_fw, f_u)
    return min(speed_bound_turns_at_most(T, L, f_bw, f_fw, f_u), windows)
