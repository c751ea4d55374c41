"""Compiled adaptive Dormand–Prince 5(4) integrator of the dimensionless 8-DOF gear-pair model.

Method (the one of MATLAB's ``ode45``): the explicit Runge–Kutta pair of Dormand & Prince
(J. Comput. Appl. Math. 6, 1980, 19–26) with the coefficients, FSAL property, 4th-order dense
output and PI step-size control of Hairer, Nørsett & Wanner, *Solving Ordinary Differential
Equations I*, 2nd ed., Springer 1993, §II.4–II.6 (Table 5.2 and the DOPRI5 code):

    error norm   err = sqrt( (1/n) Σ_i (ŷ_i − y_i)² / sc_i² ),  sc_i = atol + rtol·max(|y0_i|, |y1_i|)
    new step     h_new = h / clip(fac/0.9, 1/10, 5),  fac = err^(1/5 − 0.75 β) / err_old^β  (β = 0.04);
                 accept when err ≤ 1.

Two kinds of landing points:

* **Poincaré times** τ_k = k·T, T = 2π/ω_h (one mesh period): the step before τ_k is shortened to
  end exactly there, so the Poincaré samples are step end points, not interpolated values.
* **Switching surfaces** δ = ±b of the backlash dead zone: the dense-output polynomial δ(θ),
  θ ∈ [0, 1], of every trial step (a scalar quartic, δ being linear in the state) is scanned on
  eight sub-intervals for a sign change of δ ∓ b against the recorded side; at a crossing θ* the
  step is retaken from the same start with size θ*·h and refined (root of the new step's own
  dense output: re-scanned when the step went out and back, extrapolated beyond θ = 1 when it
  stopped short) until |δ ∓ b| ≤ 1e-12·max(1, b̄) at its end. Only then the error test is
  applied, so no accepted step straddles a kink of the right-hand side and the Runge–Kutta order
  is kept.

Largest Lyapunov exponent: two-trajectory method of Benettin, Galgani, Giorgilli & Strelcyn
(Meccanica 15, 1980, 9–20): a shadow trajectory at distance d0 is integrated by the same
integrator (with its own steps and switching events) over every mesh period and renormalised to
d0 at every Poincaré time; λ_1 = Σ ln(d_k/d0) / (N T). The vector field is continuous and
piecewise linear in the state (the dead zone f is continuous), so no saltation correction is
needed and the finite-distance estimate converges for small d0.

Exact one-period map while the teeth stay in contact (``linear_map``): on the contact branch
δ > b the dead zone is f(δ) = δ − b, so the field is linear time-periodic, and with the shift
x̃ = x − b (δ̃ = δ − b) it is the field of the same model with b = 0. Its Poincaré map over one mesh
period is affine, ỹ_{k+1} = Φ ỹ_k + c (Floquet; Φ the monodromy matrix). Φ (14 homogeneous
runs from the unit vectors, F̄_0 = 0, no TE term) and c (one run from ỹ = 0 with the full forcing)
are integrated once per parameter point with this integrator at rtol/100, atol/100, together with
δ̃ on a uniform grid of ``8 × steps`` points per period (δ̃(t_m) = G_m·ỹ_k + h_m, exact in ỹ_k).
The periods are then advanced by the map as long as δ̃ > 0 on that grid with a margin of the
largest change of δ̃ between neighbouring grid points; at the first period that fails the test
the run continues with the event-located integration from that period's exact Poincaré state (from
the period before the Lyapunov shadow starts when the shadow is already running). With b = 0 the
field is linear everywhere and the map is used throughout. The Lyapunov shadow on the map is the
same two-trajectory renormalisation (the shadow advanced by the same map). Valid because the map
is exact for the linear field; the samples differ from the step-by-step integration only by the
integration error (tested against it and against DOP853).

Status codes (never dropped, always returned): 0 ok, 1 the state left the bound |y_i| ≤ y_max or
became non-finite (unbounded response), 2 step size underflow, 3 too many steps in one period.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .model import (
    N_STATE,
    P_B,
    P_CG,
    P_CP,
    P_F0,
    P_KG,
    P_KP,
    P_MUG,
    P_MUP,
    P_N,
    P_OMEGA,
    P_PHASE,
    P_ZETA,
)

STATUS_OK = 0
STATUS_UNBOUNDED = 1
STATUS_STEP_UNDERFLOW = 2
STATUS_TOO_MANY_STEPS = 3
STATUS_NAMES = {0: "ok", 1: "unbounded", 2: "step size underflow", 3: "too many steps"}

# Dormand–Prince 5(4) coefficients (Hairer, Nørsett & Wanner 1993, Table II.5.2)
C2, C3, C4, C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
A21 = 1.0 / 5.0
A31, A32 = 3.0 / 40.0, 9.0 / 40.0
A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
A51, A52, A53, A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
A61, A62, A63, A64, A65 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0
A71, A73, A74, A75, A76 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
# error coefficients b_i − b̂_i
E1, E3, E4, E5, E6, E7 = (71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
                          22.0 / 525.0, -1.0 / 40.0)
# dense output (Shampine 1986, as in DOPRI5 of Hairer & Wanner)
D1, D3, D4, D5, D6, D7 = (-12715105075.0 / 11282082432.0, 87487479700.0 / 32700410799.0,
                          -10690763975.0 / 1880347072.0, 701980252875.0 / 199316789632.0,
                          -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0)

BETA = 0.04
SAFE = 0.9
FAC_MIN = 0.2   # smallest step shrink factor 1/5 ... written as facc1 = 1/FAC_MIN
FAC_MAX = 10.0  # largest growth
N_SCAN = 8      # sub-intervals of the event scan per step


@njit(cache=True)
def fourier_terms(c1, s1, cos_c, sin_c):
    """(Σ a_j cos jψ + b_j sin jψ, Σ −j²(a_j cos jψ + b_j sin jψ)) from c1 = cos ψ, s1 = sin ψ by
    the angle-addition recurrence cos((j+1)ψ) = cos jψ cos ψ − sin jψ sin ψ,
    sin((j+1)ψ) = sin jψ cos ψ + cos jψ sin ψ (no further trigonometric calls)."""
    cj = c1
    sj = s1
    val = 0.0
    dd = 0.0
    for j in range(cos_c.size):
        term = cos_c[j] * cj + sin_c[j] * sj
        val += term
        dd -= (j + 1.0) * (j + 1.0) * term
        cn = cj * c1 - sj * s1
        sj = sj * c1 + cj * s1
        cj = cn
    return val, dd


@njit(cache=True)
def dead_zone(delta, b):
    """f(δ) = δ − b (δ > b), 0 (|δ| ≤ b), δ + b (δ < −b): backlash of half-width b ≥ 0."""
    if delta > b:
        return delta - b
    if delta < -b:
        return delta + b
    return 0.0


@njit(cache=True)
def mesh_deflection(y, p):
    """δ̄ = n·(ū_p − ū_g) + x̄ and its rate (dimensionless)."""
    n0, n1, n2 = p[P_N], p[P_N + 1], p[P_N + 2]
    d = n0 * (y[0] - y[3]) + n1 * (y[1] - y[4]) + n2 * (y[2] - y[5]) + y[6]
    dd = n0 * (y[7] - y[10]) + n1 * (y[8] - y[11]) + n2 * (y[9] - y[12]) + y[13]
    return d, dd


@njit(cache=True)
def rhs(t, y, p, kc, ks, ec, es, dy):
    """Dimensionless 8-DOF right-hand side (docs/dynamics.md, eqs. D1–D3); writes dy in place.

    y = [ū_p(3), ū_g(3), x̄, ū_p'(3), ū_g'(3), x̄'];  ψ = ω_h τ + ψ0;
    F̄ = k̄(ψ) f(δ̄) + 2ζ δ̄',  k̄ = 1 + Σ (kc_j cos jψ + ks_j sin jψ);
    ū_p'' = −C̄_p ū_p' − K̄_p ū_p − μ_p n F̄;  ū_g'' = −C̄_g ū_g' − K̄_g ū_g + μ_g n F̄;
    x̄'' = F̄_0 − F̄ − ω_h² ē_ψψ.
    """
    w = p[P_OMEGA]
    psi = w * t + p[P_PHASE]
    c1 = np.cos(psi)
    s1 = np.sin(psi)
    kv, _ = fourier_terms(c1, s1, kc, ks)
    _, edd = fourier_terms(c1, s1, ec, es)
    d, ddot = mesh_deflection(y, p)
    force = (1.0 + kv) * dead_zone(d, p[P_B]) + 2.0 * p[P_ZETA] * ddot
    mup = p[P_MUP]
    mug = p[P_MUG]
    for i in range(7):
        dy[i] = y[7 + i]
    for i in range(3):
        ap = -mup * p[P_N + i] * force
        ag = mug * p[P_N + i] * force
        for j in range(3):
            ap -= p[P_KP + 3 * i + j] * y[j] + p[P_CP + 3 * i + j] * y[7 + j]
            ag -= p[P_KG + 3 * i + j] * y[3 + j] + p[P_CG + 3 * i + j] * y[10 + j]
        dy[7 + i] = ap
        dy[10 + i] = ag
    dy[13] = p[P_F0] - force - w * w * edd


@njit(cache=True)
def _dense_delta(r, theta):
    """δ on the 4th-order dense-output polynomial of the last step, at θ ∈ [0, 1]."""
    return r[0] + theta * (r[1] + (1.0 - theta) * (r[2] + theta * (r[3] + (1.0 - theta) * r[4])))


@njit(cache=True)
def _parabola_vertex(dm, dc, dp):
    """Offset (in grid spacings, within ±1) and value of the vertex of the parabola through
    (−1, dm), (0, dc), (1, dp); (0, dc) when the three are collinear."""
    curv = dp - 2.0 * dc + dm
    if curv == 0.0:
        return 0.0, dc
    off = min(max(-0.5 * (dp - dm) / curv, -1.0), 1.0)
    return off, dc + 0.5 * off * (dp - dm) + 0.5 * off * off * curv


@njit(cache=True)
def _refine_extremum(r, j):
    """δ on the step's dense polynomial at the parabolic vertex through the scan points around
    index j (θ = j/N_SCAN): the extreme of δ between scan points, to O(Δθ³)."""
    jc = min(max(j, 1), N_SCAN - 1)
    dth = 1.0 / N_SCAN
    off, _ = _parabola_vertex(_dense_delta(r, (jc - 1) * dth), _dense_delta(r, jc * dth),
                              _dense_delta(r, (jc + 1) * dth))
    return _dense_delta(r, (jc + off) * dth)


@njit(cache=True)
def _root(r, level, ta, tb, ga, gb):
    """Root of δ(θ) − level in [ta, tb] (ga, gb of opposite sign) by Illinois regula falsi."""
    side = 0
    for _ in range(200):
        if tb - ta <= 1e-15:
            break
        tc = (ta * gb - tb * ga) / (gb - ga)
        if not (tc > ta and tc < tb):
            tc = 0.5 * (ta + tb)
        gc = _dense_delta(r, tc) - level
        if gc == 0.0:
            return tc
        if (gc > 0.0) == (gb > 0.0):
            tb, gb = tc, gc
            if side == -1:
                ga *= 0.5
            side = -1
        else:
            ta, ga = tc, gc
            if side == 1:
                gb *= 0.5
            side = 1
    return tb


@njit(cache=True)
def _rk_step(t, y, h, k1, p, kc, ks, ec, es, k2, k3, k4, k5, k6, k7, ytmp, ynew):
    """One Dormand–Prince step from (t, y) with f(t, y) = k1 given; ynew, k7 = f(t+h, ynew)."""
    n = y.size
    for i in range(n):
        ytmp[i] = y[i] + h * A21 * k1[i]
    rhs(t + C2 * h, ytmp, p, kc, ks, ec, es, k2)
    for i in range(n):
        ytmp[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i])
    rhs(t + C3 * h, ytmp, p, kc, ks, ec, es, k3)
    for i in range(n):
        ytmp[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i])
    rhs(t + C4 * h, ytmp, p, kc, ks, ec, es, k4)
    for i in range(n):
        ytmp[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i])
    rhs(t + C5 * h, ytmp, p, kc, ks, ec, es, k5)
    for i in range(n):
        ytmp[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i])
    rhs(t + h, ytmp, p, kc, ks, ec, es, k6)
    for i in range(n):
        ynew[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i])
    rhs(t + h, ynew, p, kc, ks, ec, es, k7)


@njit(cache=True)
def _error_norm(y, ynew, h, k1, k3, k4, k5, k6, k7, rtol, atol):
    n = y.size
    s = 0.0
    for i in range(n):
        sc = atol + rtol * max(abs(y[i]), abs(ynew[i]))
        e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]) / sc
        s += e * e
    return np.sqrt(s / n)


@njit(cache=True)
def _dense_coeffs(y, ynew, h, k1, k3, k4, k5, k6, k7, p, r):
    """Coefficients of δ(θ) on the step's dense output (δ is linear in the state, so the scalar
    polynomial has the coefficients δ(r_m) of the state polynomial's vectors r_m)."""
    n0, n1, n2 = p[P_N], p[P_N + 1], p[P_N + 2]
    for m in range(5):
        r[m] = 0.0
    for i in range(7):
        if i < 3:
            wi = (n0, n1, n2)[i]
        elif i < 6:
            wi = -(n0, n1, n2)[i - 3]
        else:
            wi = 1.0
        dy = ynew[i] - y[i]
        bsp = h * k1[i] - dy
        r[0] += wi * y[i]
        r[1] += wi * dy
        r[2] += wi * bsp
        r[3] += wi * (dy - h * k7[i] - bsp)
        r[4] += wi * h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i])


@njit(cache=True)
def _dense_state(y, ynew, h, k1, k3, k4, k5, k6, k7, theta, out):
    """Full state on the 4th-order dense output at θ ∈ [0, 1]."""
    for i in range(y.size):
        dy = ynew[i] - y[i]
        bsp = h * k1[i] - dy
        r4 = dy - h * k7[i] - bsp
        r5 = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i])
        out[i] = y[i] + theta * (dy + (1.0 - theta) * (bsp + theta * (r4 + (1.0 - theta) * r5)))


@njit(cache=True)
def _scan(r, b, sides):
    """First crossing θ* ∈ (0, 1] of δ(θ) = ±b on the dense polynomial, or (2, −1) if none.

    The start of the step is taken to be on the recorded side ``sides[s]`` of surface s."""
    theta_ev = 2.0
    which = -1
    for s in range(2):
        level = b if s == 0 else -b
        side = sides[s]
        ga = side * abs(r[0] - level)
        ta = 0.0
        for j in range(1, N_SCAN + 1):
            tb = j / N_SCAN
            if tb >= theta_ev:
                break
            gb = _dense_delta(r, tb) - level
            if (gb > 0.0 and side < 0) or (gb < 0.0 and side > 0):
                th = _root(r, level, ta, tb, ga, gb)
                if th < theta_ev:
                    theta_ev = th
                    which = s
                break
            ta, ga = tb, gb
    return theta_ev, which


@njit(cache=True)
def advance(y, t0, t1, h, p, kc, ks, ec, es, rtol, atol, y_max, max_steps, sides, stats,
            hist_dt, hist_t, hist_y, hist_n, hist_start):
    """Integrate y (in place) from τ = t0 to exactly τ = t1, landing on every switching event.

    Per step: trial step of the proposed size; if its dense δ(θ) crosses δ = ±b at θ* < 1 the
    step is retaken with size θ*·h (repeated until the crossing sits at the step end,
    |δ ∓ b| ≤ 1e-12·max(1, b)), and only then the error test is applied, so no accepted step
    straddles a kink.
    ``sides`` (2 ints) holds the side (+1/−1) of δ − b and δ + b and is updated; ``stats`` =
    [δ_min, δ_max, n_steps, n_rejected, n_events] is updated. Dense samples at τ = hist_start +
    j·hist_dt within (t0, t1] go to hist_t/hist_y while hist_n[0] < len(hist_t).
    Returns (status, next step size).
    """
    n = y.size
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    k5 = np.empty(n)
    k6 = np.empty(n)
    k7 = np.empty(n)
    ytmp = np.empty(n)
    ynew = np.empty(n)
    r = np.empty(5)
    b = p[P_B]
    use_events = b > 0.0
    span = t1 - t0
    rhs(t0, y, p, kc, ks, ec, es, k1)
    t = t0
    facold = 1e-4
    h = min(h, span)
    h_min = 1e-13 * max(1.0, abs(t1))
    steps = 0
    hist_cap = hist_t.size
    while t < t1:
        if steps >= max_steps:
            return STATUS_TOO_MANY_STEPS, h
        steps += 1
        land = False
        h_prop = h
        if t + h >= t1 - 1e-12 * span:
            h = t1 - t
            land = True
        h_try = h
        which = -1
        at_surface = False
        if use_events:
            _rk_step(t, y, h_try, k1, p, kc, ks, ec, es, k2, k3, k4, k5, k6, k7, ytmp, ynew)
            _dense_coeffs(y, ynew, h_try, k1, k3, k4, k5, k6, k7, p, r)
            if np.isfinite(r[0] + r[1] + r[2] + r[3] + r[4]):
                th, which = _scan(r, b, sides)
                if which >= 0:
                    level = b if which == 0 else -b
                    side = sides[which]
                    tol_g = 1e-12 * max(1.0, b)
                    for _it in range(12):
                        g_end = r[0] + r[1] - level
                        if abs(g_end) <= tol_g:
                            at_surface = True
                            break
                        if (g_end > 0.0) == (side > 0):  # the step ends on the starting side
                            th_in, w_in = _scan(r, b, sides)
                            if w_in == which:
                                # out and back within the step (a short dip through the surface):
                                # its first crossing, found by the scan
                                th = th_in
                            else:
                                # the step ends short of the surface: root of the (accurate) dense
                                # polynomial extrapolated beyond θ = 1
                                ta, ga = 1.0, g_end
                                th = -1.0
                                for tb in (1.0625, 1.125, 1.25, 1.5, 2.0):
                                    gb = _dense_delta(r, tb) - level
                                    if (gb > 0.0) != (ga > 0.0):
                                        th = _root(r, level, ta, tb, ga, gb)
                                        break
                                    ta, ga = tb, gb
                                if th < 0.0:
                                    break
                        else:
                            g0 = side * abs(r[0] - level)
                            th = _root(r, level, 0.0, 1.0, g0, g_end)
                        if th * h_try <= h_min or th * h_try >= h:
                            break
                        h_try = th * h_try
                        land = False
                        _rk_step(t, y, h_try, k1, p, kc, ks, ec, es, k2, k3, k4, k5, k6, k7, ytmp, ynew)
                        _dense_coeffs(y, ynew, h_try, k1, k3, k4, k5, k6, k7, p, r)
                        if not np.isfinite(r[0] + r[1]):
                            break
                    if not at_surface:
                        g_end = r[0] + r[1] - level
                        which = -1 if (g_end > 0.0) == (side > 0) else which
        else:
            _rk_step(t, y, h_try, k1, p, kc, ks, ec, es, k2, k3, k4, k5, k6, k7, ytmp, ynew)
        err = _error_norm(y, ynew, h_try, k1, k3, k4, k5, k6, k7, rtol, atol)
        if not np.isfinite(err):
            err = 1e10
        fac11 = err ** (0.2 - BETA * 0.75)
        if err > 1.0:
            stats[3] += 1
            h = h_try / min(1.0 / FAC_MIN, fac11 / SAFE)
            if h < h_min:
                return STATUS_STEP_UNDERFLOW, h
            continue
        # accepted
        if not use_events:
            _dense_coeffs(y, ynew, h_try, k1, k3, k4, k5, k6, k7, p, r)
        if which >= 0:
            sides[which] = -sides[which]
            stats[4] += 1
        t_new = t1 if land else t + h_try
        dmin = r[0]
        dmax = r[0]
        jmin = 0
        jmax = 0
        for j in range(1, N_SCAN + 1):
            dj = _dense_delta(r, j / N_SCAN)
            if dj < dmin:
                dmin, jmin = dj, j
            if dj > dmax:
                dmax, jmax = dj, j
        if dmin < stats[0]:
            stats[0] = min(dmin, _refine_extremum(r, jmin))
        if dmax > stats[1]:
            stats[1] = max(dmax, _refine_extremum(r, jmax))
        # dense history samples in (t, t_new]
        if hist_dt > 0.0:
            while hist_n[0] < hist_cap:
                ts = hist_start + hist_n[0] * hist_dt
                if ts > t_new + 1e-12 * span:
                    break
                if ts < t - 1e-12 * span:
                    hist_n[0] += 1
                    continue
                th = min(max((ts - t) / h_try, 0.0), 1.0)
                _dense_state(y, ynew, h_try, k1, k3, k4, k5, k6, k7, th, ytmp)
                hist_t[hist_n[0]] = ts
                for i in range(n):
                    hist_y[hist_n[0], i] = ytmp[i]
                hist_n[0] += 1
        for i in range(n):
            y[i] = ynew[i]
            k1[i] = k7[i]
        t = t_new
        stats[2] += 1
        for i in range(n):
            if not (abs(y[i]) <= y_max):
                return STATUS_UNBOUNDED, h
        # PI step-size controller (Hairer & Wanner's DOPRI5) on the accepted step; after a step
        # truncated at an event the next one grows from the truncated size
        fac = fac11 / facold ** BETA
        fac = max(1.0 / FAC_MAX, min(1.0 / FAC_MIN, fac / SAFE))
        facold = max(err, 1e-4)
        h = h_try / fac
        if land:
            # the step cut to land on t1 says little about the next one: keep the larger proposal
            h = max(h, h_prop)
            break
    return STATUS_OK, h


@njit(cache=True)
def _set_sides(y, p, sides):
    d, dd = mesh_deflection(y, p)
    b = p[P_B]
    for s in range(2):
        level = b if s == 0 else -b
        g = d - level
        if g > 0.0 or (g == 0.0 and dd >= 0.0):
            sides[s] = 1
        else:
            sides[s] = -1


@njit(cache=True)
def simulate(y0, p, kc, ks, ec, es, n_transient, n_sampled, rtol, atol, y_max, max_steps,
             lle, d0, lle_settle, hist_per_period, hist_periods):
    """Transient + sampled mesh periods of the dimensionless model from state y0 at τ = 0.

    Returns ``(y_end, samples (n_sampled, 14), delta_range [min, max] over the sampled periods,
    lle (per unit τ; NaN when not computed), status, stats [δmin, δmax, steps, rejected, events],
    hist_t, hist_y)``. Samples are taken at τ_k = (n_transient + k + 1)·T. The dense history
    covers the last ``hist_periods`` sampled periods with ``hist_per_period`` points per period.
    """
    n = y0.size
    T = 2.0 * np.pi / p[P_OMEGA]
    y = y0.copy()
    samples = np.full((n_sampled, n), np.nan)
    stats = np.zeros(5)
    stats[0] = np.inf
    stats[1] = -np.inf
    sides = np.zeros(2, dtype=np.int64)
    _set_sides(y, p, sides)
    h = 0.01 * T
    status = STATUS_OK
    n_hist = hist_per_period * hist_periods if hist_per_period > 0 else 0
    hist_t = np.full(n_hist, np.nan)
    hist_y = np.full((n_hist, n), np.nan)
    hist_n = np.zeros(1, dtype=np.int64)
    hist_dt = T / hist_per_period if hist_per_period > 0 else 0.0
    hist_start = (n_transient + n_sampled - hist_periods) * T + hist_dt if n_hist > 0 else 0.0
    dummy_t = np.empty(0)
    dummy_y = np.empty((0, n))
    dummy_n = np.zeros(1, dtype=np.int64)
    # shadow trajectory for the Lyapunov exponent
    ys = y.copy()
    sides_s = sides.copy()
    stats_s = np.zeros(5)
    stats_s[0] = np.inf
    stats_s[1] = -np.inf
    hs = h
    lle_sum = 0.0
    lle_count = 0
    start_shadow = max(0, n_transient - lle_settle)
    total = n_transient + n_sampled
    delta_range = np.array([np.inf, -np.inf])
    for k in range(total):
        t0 = k * T
        t1 = (k + 1) * T
        if k == n_transient:
            stats[0] = np.inf
            stats[1] = -np.inf
        if k >= n_transient:
            st, h = advance(y, t0, t1, h, p, kc, ks, ec, es, rtol, atol, y_max, max_steps, sides,
                            stats, hist_dt, hist_t, hist_y, hist_n, hist_start)
        else:
            st, h = advance(y, t0, t1, h, p, kc, ks, ec, es, rtol, atol, y_max, max_steps, sides,
                            stats, 0.0, dummy_t, dummy_y, dummy_n, 0.0)
        if st != STATUS_OK:
            status = st
            break
        if k >= n_transient:
            for i in range(n):
                samples[k - n_transient, i] = y[i]
        if lle and k + 1 >= start_shadow:
            if k + 1 == start_shadow:
                # start the shadow at distance d0 along a fixed direction (all states)
                for i in range(n):
                    ys[i] = y[i] + d0 / np.sqrt(n)
                _set_sides(ys, p, sides_s)
                hs = h
                continue
            st2, hs = advance(ys, t0, t1, hs, p, kc, ks, ec, es, rtol, atol, y_max, max_steps,
                              sides_s, stats_s, 0.0, dummy_t, dummy_y, dummy_n, 0.0)
            if st2 != STATUS_OK:
                status = st2
                break
            dist = 0.0
            for i in range(n):
                dist += (ys[i] - y[i]) ** 2
            dist = np.sqrt(dist)
            if not (dist > 0.0) or not np.isfinite(dist):
                for i in range(n):
                    ys[i] = y[i] + d0 / np.sqrt(n)
            else:
                if k >= n_transient:
                    lle_sum += np.log(dist / d0)
                    lle_count += 1
                for i in range(n):
                    ys[i] = y[i] + (ys[i] - y[i]) * (d0 / dist)
            _set_sides(ys, p, sides_s)
    delta_range[0] = stats[0]
    delta_range[1] = stats[1]
    lle_val = lle_sum / (lle_count * T) if lle_count > 0 else np.nan
    return y, samples, delta_range, lle_val, status, stats, hist_t, hist_y


@njit(cache=True)
def affine_iterate(phi, c, g, hv, y0, n_transient, n_sampled, y_max, lle, d0, lle_settle, T, check):
    """Advance the Poincaré state ỹ (shifted, b = 0 coordinates) by ỹ ← Φ ỹ + c while δ̃ = G ỹ + h
    stays positive on the grid of one period (with a margin of the largest grid jump of δ̃).

    Returns ``(k_stop, y_states (total+1, 14), samples (n_sampled, 14), [δ̃min, δ̃max] over the
    sampled periods done, lle_sum, lle_count, status)``: k_stop = the first period not advanced
    (total when all were), y_states[k] = ỹ at τ = kT for k ≤ k_stop."""
    n = y0.size
    m = hv.size
    total = n_transient + n_sampled
    ys_all = np.full((total + 1, n), np.nan)
    samples = np.full((n_sampled, n), np.nan)
    y = y0.copy()
    for i in range(n):
        ys_all[0, i] = y[i]
    sh = np.zeros(n)
    ynew = np.empty(n)
    shn = np.empty(n)
    dr = np.array([np.inf, -np.inf])
    start_shadow = max(0, n_transient - lle_settle)
    lle_sum = 0.0
    lle_count = 0
    # bound of |G_m·v| over the grid: ‖G_m‖₂ ‖v‖₂ ≤ gnorm ‖v‖₂
    gnorm = 0.0
    for j in range(m):
        sg = 0.0
        for i in range(n):
            sg += g[j, i] * g[j, i]
        gnorm = max(gnorm, np.sqrt(sg))
    y_ref = y.copy()
    dgrid = np.empty(m)
    slack_ref = -1.0   # dmin − jump at y_ref (negative: no reference yet)
    for k in range(total):
        # without backlash (check False) the field is linear everywhere: the grid is evaluated only
        # for the deflection extremes of the sampled periods
        safe = True
        if check:
            # skip the grid when the reference's slack covers the change since it:
            # dmin(y) ≥ dmin_ref − gnorm Δ, jump(y) ≤ jump_ref + 2 gnorm Δ
            dist = 0.0
            for i in range(n):
                dist += (y[i] - y_ref[i]) ** 2
            safe = slack_ref > 3.0 * gnorm * np.sqrt(dist)
        if k >= n_transient or not safe:
            dmin = np.inf
            dmax = -np.inf
            jmin = 0
            jmax = 0
            jump = 0.0
            prev = 0.0
            for j in range(m):
                d = hv[j]
                for i in range(n):
                    d += g[j, i] * y[i]
                dgrid[j] = d
                if d < dmin:
                    dmin, jmin = d, j
                if d > dmax:
                    dmax, jmax = d, j
                if j > 0 and abs(d - prev) > jump:
                    jump = abs(d - prev)
                prev = d
            if check and not (dmin > jump):
                return k, ys_all, samples, dr, lle_sum, lle_count, STATUS_OK
            if not safe:
                slack_ref = dmin - jump
                for i in range(n):
                    y_ref[i] = y[i]
            if k >= n_transient:
                # extremes between grid points: parabolic vertex of the three around them
                if dmin < dr[0]:
                    jc = min(max(jmin, 1), m - 2)
                    _, v = _parabola_vertex(dgrid[jc - 1], dgrid[jc], dgrid[jc + 1])
                    dr[0] = min(dmin, v)
                if dmax > dr[1]:
                    jc = min(max(jmax, 1), m - 2)
                    _, v = _parabola_vertex(dgrid[jc - 1], dgrid[jc], dgrid[jc + 1])
                    dr[1] = max(dmax, v)
        for i in range(n):
            acc = c[i]
            for j in range(n):
                acc += phi[i, j] * y[j]
            ynew[i] = acc
        for i in range(n):
            y[i] = ynew[i]
            ys_all[k + 1, i] = y[i]
        for i in range(n):
            if not (abs(y[i]) <= y_max):
                return k + 1, ys_all, samples, dr, lle_sum, lle_count, STATUS_UNBOUNDED
        if k >= n_transient:
            for i in range(n):
                samples[k - n_transient, i] = y[i]
        if lle and k + 1 >= start_shadow:
            if k + 1 == start_shadow:
                for i in range(n):
                    sh[i] = d0 / np.sqrt(n)
                continue
            # the shadow's offset from the main state advances by Φ (the map is affine)
            dist = 0.0
            for i in range(n):
                acc = 0.0
                for j in range(n):
                    acc += phi[i, j] * sh[j]
                shn[i] = acc
                dist += acc * acc
            dist = np.sqrt(dist)
            if not (dist > 0.0) or not np.isfinite(dist):
                for i in range(n):
                    sh[i] = d0 / np.sqrt(n)
            else:
                if k >= n_transient:
                    lle_sum += np.log(dist / d0)
                    lle_count += 1
                for i in range(n):
                    sh[i] = shn[i] * (d0 / dist)
    return total, ys_all, samples, dr, lle_sum, lle_count, STATUS_OK


def period_map(dm, rtol: float, atol: float, max_steps: int):
    """(Φ, c, G, h, steps) of the contact-branch field of ``dm`` in shifted coordinates (x̃ = x − b,
    the b = 0 field): ỹ(T) = Φ ỹ(0) + c and δ̃(t_m) = G_m·ỹ(0) + h_m on the uniform grid
    t_m = m·T/M, m = 1..M, M = 8 × the steps of the forced run from ỹ = 0 (at least 64).
    None if an auxiliary run fails."""
    from .model import deflection

    p, kc, ks, ec, es = dm.arrays()
    pl = p.copy()
    pl[P_B] = 0.0
    ph = pl.copy()
    ph[P_F0] = 0.0
    empty = np.zeros(0)
    n = N_STATE
    # a first forced run from ỹ = 0 sizes the grid (a property of the parameter point only)
    y, _, _, _, st, stats, _, _ = simulate(np.zeros(n), pl, kc, ks, ec, es, 0, 1, rtol, atol, 1e300,
                                           max_steps, False, 1e-6, 0, 0, 0)
    if st != STATUS_OK:
        return None
    m = max(64, 8 * int(stats[2]))
    steps = int(stats[2])
    y, _, _, _, st, stats, _, hy = simulate(np.zeros(n), pl, kc, ks, ec, es, 0, 1, rtol, atol, 1e300,
                                            max_steps, False, 1e-6, 0, m, 1)
    if st != STATUS_OK or not np.all(np.isfinite(hy)):
        return None
    steps += int(stats[2])
    c = y.copy()
    hv = deflection(hy, pl)
    phi = np.empty((n, n))
    g = np.empty((m, n))
    for i in range(n):
        e = np.zeros(n)
        e[i] = 1.0
        y, _, _, _, st, stats, _, hy = simulate(e, ph, kc, ks, empty, empty, 0, 1, rtol, atol, 1e300,
                                                max_steps, False, 1e-6, 0, m, 1)
        if st != STATUS_OK or not np.all(np.isfinite(hy)):
            return None
        steps += int(stats[2])
        phi[:, i] = y
        g[:, i] = deflection(hy, ph)
    return phi, c, g, hv, steps


def _run_map(dm, y0, n_transient, n_sampled, *, rtol, atol, y_max, max_steps, lle, d0, lle_settle):
    """The exact one-period map of :func:`affine_iterate` (docs above); a result dict like
    :func:`run`'s plus ``restart`` = (period, state) where the event-located integration must take
    over (None when the map did all periods)."""
    p = dm.p
    b = p[P_B]
    T = 2.0 * np.pi / p[P_OMEGA]
    total = n_transient + n_sampled
    pm = period_map(dm, rtol * 1e-2, atol * 1e-2, max_steps)
    if pm is None:
        return None
    phi, c, g, hv, steps = pm
    yt = np.asarray(y0, float).copy()
    yt[6] -= b
    k_stop, ys_all, samples, dr, lle_sum, lle_count, status = affine_iterate(
        phi, c, g, hv, yt, int(n_transient), int(n_sampled), float(y_max), bool(lle), float(d0),
        int(lle_settle), T, b > 0.0)
    ys_all[:, 6] += b
    samples[:, 6] += b
    out = {"samples": samples, "delta_range": dr + b, "status": int(status), "steps": steps, "rejected": 0,
           "events": 0, "map_periods": int(k_stop), "restart": None}
    if status != STATUS_OK or k_stop == total:
        out["y_end"] = ys_all[k_stop].copy()
        out["lle"] = lle_sum / (lle_count * T) if lle_count > 0 else np.nan
        if status != STATUS_OK:
            out["samples"][max(k_stop - n_transient, 0):] = np.nan
        return out
    start_shadow = max(0, n_transient - lle_settle)
    j = min(k_stop, start_shadow - 1) if (lle and k_stop >= start_shadow) else k_stop
    j = max(j, 0)
    out["map_periods"] = j
    out["restart"] = (j, ys_all[j].copy())
    return out


# --------------------------------------------------------------------------------------------
# Python driver and SciPy reference


def run(dm, y0, n_transient: int, n_sampled: int, *, rtol: float = 1e-8, atol: float = 1e-10,
        y_max: float = 1e6, max_steps: int = 200000, lle: bool = False, d0: float = 1e-6,
        lle_settle: int = 50, hist_per_period: int = 0, hist_periods: int = 0,
        linear_map: bool = False) -> dict:
    """:func:`simulate` on a :class:`~hypoidlab.dynamics.model.Dimensionless` model; a dict of
    the results (``y_end``, ``samples``, ``delta_range``, ``lle``, ``status``, ``steps``,
    ``rejected``, ``events``, ``hist_t``, ``hist_y``, ``map_periods``).

    ``linear_map``: advance the periods in which the teeth stay in contact (all, when b = 0) by
    the exact one-period affine map (module docstring); ``map_periods`` = the periods so advanced
    (0 without). Not used with a dense history (``hist_per_period`` > 0)."""
    y0 = np.ascontiguousarray(y0, dtype=float)
    if y0.shape != (N_STATE,):
        raise ValueError(f"initial state must have {N_STATE} components, got shape {y0.shape}")
    if hist_periods > n_sampled:
        raise ValueError("hist_periods must not exceed n_sampled")
    nt, ns = int(n_transient), int(n_sampled)
    kw = dict(rtol=float(rtol), atol=float(atol), y_max=float(y_max), max_steps=int(max_steps), lle=bool(lle),
              d0=float(d0), lle_settle=int(lle_settle))
    head = None
    if linear_map and hist_per_period <= 0 and ns > 0:
        head = _run_map(dm, y0, nt, ns, **kw)
        if head is not None and head["restart"] is None:
            head.pop("restart")
            head.update(hist_t=np.full(0, np.nan), hist_y=np.full((0, N_STATE), np.nan))
            return head
    j = 0
    if head is not None:
        j, y0 = head["restart"]
        y0 = np.ascontiguousarray(y0)
    nt2 = max(nt - j, 0)
    ns2 = ns - max(j - nt, 0)
    y, s, dr, lam, status, stats, ht, hy = simulate(
        y0, *dm.arrays(), nt2, ns2, kw["rtol"], kw["atol"], kw["y_max"], kw["max_steps"], kw["lle"],
        kw["d0"], kw["lle_settle"], int(hist_per_period), int(hist_periods))
    out = {"y_end": y, "samples": s, "delta_range": dr, "lle": lam, "status": int(status),
           "steps": int(stats[2]), "rejected": int(stats[3]), "events": int(stats[4]),
           "hist_t": ht, "hist_y": hy, "map_periods": 0}
    if head is not None and j > 0:
        done = max(j - nt, 0)   # sampled periods already advanced by the map
        samples = head["samples"].copy()
        samples[done:] = s
        hd = head["delta_range"]
        out.update(samples=samples, steps=out["steps"] + head["steps"], map_periods=j,
                   delta_range=np.array([min(dr[0], hd[0]), max(dr[1], hd[1])]))
    elif head is not None:
        out["steps"] += head["steps"]
    return out


def reference_poincare(dm, y0, n_periods: int, *, method: str = "DOP853", rtol: float = 1e-12,
                       atol: float = 1e-14, events: bool = True, max_step: float = np.inf):
    """Poincaré samples y(kT), k = 1..n_periods, with :func:`scipy.integrate.solve_ivp` on the
    NumPy right-hand side. With ``events`` the integration is restarted on every switching
    surface δ = ±b (terminal events with direction, one linear branch of the dead zone per
    segment), so the reference resolves the kinks as well; without, it integrates straight
    through them. scipy locates an event only where the sign differs between its step ends:
    ``max_step`` (dimensionless time) resolves contact dips shorter than its steps. Returns
    (samples (n, 14), number of RHS evaluations)."""
    from scipy.integrate import solve_ivp

    from .model import deflection, rhs_numpy

    p, kc, ks, ec, es = dm.arrays()
    b = p[P_B]
    period = 2.0 * np.pi / p[P_OMEGA]
    y = np.asarray(y0, dtype=float).copy()
    out = np.empty((n_periods, y.size))
    nfev = 0
    if not events or b <= 0:
        fun = lambda t, yy: rhs_numpy(t, yy, p, kc, ks, ec, es)  # noqa: E731
        sol = solve_ivp(fun, (0.0, n_periods * period), y, method=method, rtol=rtol, atol=atol,
                        t_eval=period * np.arange(1, n_periods + 1), max_step=max_step)
        return sol.y.T.copy(), sol.nfev

    def region_of(yy, moving=None):
        d = deflection(yy, p)
        if moving is not None:
            return moving
        return 0 if d > b else (2 if d < -b else 1)

    def surf(level, direction):
        def g(t, yy):
            return deflection(yy, p) - level
        g.terminal = True
        g.direction = direction
        return g

    # leaving each region: 0 through δ = b downwards, 2 through δ = −b upwards, 1 through either
    leave = {0: [(surf(b, -1), 1)], 2: [(surf(-b, 1), 1)], 1: [(surf(b, 1), 0), (surf(-b, -1), 2)]}
    region = region_of(y)
    t = 0.0
    for k in range(n_periods):
        t_end = (k + 1) * period
        while True:
            evs = leave[region]
            fun = lambda tt, yy, rg=region: rhs_numpy(tt, yy, p, kc, ks, ec, es, rg)  # noqa: E731
            sol = solve_ivp(fun, (t, t_end), y, method=method, rtol=rtol, atol=atol,
                            events=[e for e, _ in evs], max_step=max_step)
            nfev += sol.nfev
            if sol.status == 1:
                hit = [i for i, te in enumerate(sol.t_events) if len(te)]
                i = min(hit, key=lambda j: sol.t_events[j][0])
                t = float(sol.t_events[i][0])
                y = sol.y_events[i][0].copy()
                region = evs[i][1]
                if t >= t_end:
                    break
                continue
            t, y = t_end, sol.y[:, -1].copy()
            break
        out[k] = y
    return out, nfev
