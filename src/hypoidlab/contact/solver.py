"""The exact load distribution of loaded tooth contact analysis: a convex QP with one equality.

At one roll position, with cells k on all tooth pairs in potential contact (docs/conventions.md,
"LTCA"), the normal cell forces p_k ≥ 0 (N) and the rigid approach θ (rad, a gear angle) satisfy
the complementarity conditions of the influence-coefficient method

    g = C p + s − h θ ≥ 0,   p ≥ 0,   p_k g_k = 0,   hᵀ p = T,

with C the compliance (m/N, symmetric positive definite), s ≥ 0 the unloaded separations (m),
h > 0 the moment arms about the gear axis (m) and T the gear torque (N m). These are exactly the
Karush–Kuhn–Tucker conditions of

    min_p  ½ pᵀ C p + sᵀ p   subject to   p ≥ 0,  hᵀ p = T,

with θ the multiplier of the equality and g that of the bounds (Conry & Seireg, "A mathematical
programming method for design of elastic bodies in contact", J. Appl. Mech. 38 (1971) 387–392;
Nocedal & Wright, *Numerical Optimization*, 2nd ed., 2006, §16.5 for the method below).

Method: the primal active-set method for convex QP (Nocedal & Wright Algorithm 16.3). The free
set F (cells allowed to carry load) defines an equality-constrained subproblem whose solution is
closed-form through a Cholesky factor of C_FF and the Schur complement of the equality:

    a = C_FF⁻¹ h_F,  b = C_FF⁻¹ s_F,  θ = (T + h_Fᵀ b) / (h_Fᵀ a),  q = θ a − b.

If q > 0 it is accepted and the most negative gap g_j (j ∉ F) is freed (or a batch of the
most negative ones, see ``add_many``); otherwise a step toward
q is taken up to the first force that reaches zero (that cell leaves F). Every iterate is
feasible (p ≥ 0, hᵀp = T), the objective decreases strictly, so the method terminates in a
finite number of steps for SPD C. The final p, θ are recomputed from the final free set, so
torque balance holds to rounding.

Start: block principal pivoting (Júdice & Pires, "A block principal pivoting algorithm for
large-scale strictly monotone linear complementarity problems", Comput. Oper. Res. 21 (1994)
587–596; Kim & Park, SIAM J. Sci. Comput. 33 (2011) 3261–3281 for the rule used here). From the
warm-start free set (that of a neighbouring roll position), every infeasible index changes side
at once: cells of F with q < 0 leave, cells outside with g < 0 join; the face is solved again.
While the number of infeasible indices falls this usually reaches the solution in 2–6 faces,
where the active-set method moves a few cells per factorisation. Pivoting alone need not
terminate, so after a few rounds without progress (or a singular face) the active-set method
above takes over from the best free set found; it gives the same unique minimiser either way.

The tangent stiffness at the final free set follows from the same factor: with F fixed,
T(θ) = (h_Fᵀ a) θ − h_Fᵀ b, so dT/dθ = h_Fᵀ C_FF⁻¹ h_F (N m/rad).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import LinAlgError, cho_factor, cho_solve


class SolverError(RuntimeError):
    """The load-distribution QP could not be solved (bad input or no convergence)."""


@dataclass(frozen=True)
class LoadSolution:
    """Solution of the load-distribution problem at one roll position and load."""

    p: np.ndarray  # (n,) N, cell normal forces
    theta: float  # rad, rigid approach as a gear angle
    gap: np.ndarray  # (n,) m, loaded gap g = C p + s − h θ (0 on loaded cells)
    active: np.ndarray  # (n,) bool, cells of the final free set (p > 0)
    iterations: int  # faces solved: pivoting rounds + active-set iterations
    angular_stiffness: float  # N m/rad, dT/dθ at the final free set, h_Fᵀ C_FF⁻¹ h_F
    dp_dtheta: np.ndarray  # (n,) N/rad, dp/dθ at the final free set: C_FF⁻¹ h_F on it, 0 elsewhere
    torque_residual: float  # |hᵀp − T| / T
    kkt_residual: float  # max(−min g, max |p g|/(|p|_∞ |g|_scale)) relative to the gap scale


def _check_inputs(C, s, h, torque, label):
    C = np.asarray(C, dtype=float)
    s = np.asarray(s, dtype=float)
    h = np.asarray(h, dtype=float)
    n = s.size
    where = f" ({label})" if label else ""
    if n == 0:
        raise SolverError(f"load distribution{where}: no cells in potential contact")
    if C.shape != (n, n) or h.shape != (n,) or s.shape != (n,):
        raise SolverError(f"load distribution{where}: shapes C {C.shape}, s {s.shape}, h {h.shape} "
                          f"do not agree (expected ({n}, {n}), ({n},), ({n},))")
    if not (np.all(np.isfinite(C)) and np.all(np.isfinite(s)) and np.all(np.isfinite(h))):
        raise SolverError(f"load distribution{where}: non-finite compliance, separation or moment arm")
    if np.any(h <= 0):
        raise SolverError(f"load distribution{where}: moment arms h must be > 0 (cell {int(np.argmin(h))} "
                          f"has h = {h.min():.3e} m): the cell cannot drive the gear")
    if not (np.isfinite(torque) and torque > 0):
        raise SolverError(f"load distribution{where}: torque must be > 0, got {torque}")
    return 0.5 * (C + C.T), s, h


def _subproblem(C, s, h, torque, free, label):
    """Minimiser on the face p_i = 0 (i ∉ free) with hᵀp = T: (indices, q, θ, dT/dθ, dq/dθ)."""
    idx = np.flatnonzero(free)
    try:
        fac = cho_factor(C[np.ix_(idx, idx)], lower=True, check_finite=False)
    except LinAlgError as exc:
        raise SolverError(f"load distribution ({label}): compliance block of {idx.size} loaded cells "
                          "is not positive definite") from exc
    ab = cho_solve(fac, np.column_stack([h[idx], s[idx]]), check_finite=False)
    a, b = ab[:, 0], ab[:, 1]
    ha = float(h[idx] @ a)
    theta = (torque + float(h[idx] @ b)) / ha
    return idx, theta * a - b, theta, ha, a


def _violation_scale(Cp, s, h, theta) -> float:
    """Gap scale max(|θ| max h, max |s|, max |Cp|) (m) of the stopping test g < −rtol·scale."""
    return max(abs(theta) * float(np.max(h)), float(np.max(np.abs(s))), float(np.max(np.abs(Cp))))


def _principal_pivoting(face, C, s, h, free, rtol, stall: int = 3, max_rounds: int = 30):
    """Free set after block principal pivoting from ``free`` (module docstring), and the number
    of faces solved (``face``: free set → :func:`_subproblem`). Stops at the solution, after
    ``stall`` rounds in a row that do not lower the number of infeasible indices, after
    ``max_rounds``, or at a singular face; returns the loaded cells (q > 0) of the face with the
    fewest infeasible indices, a start for the active-set method, which then verifies or
    finishes it."""
    best, best_count, stalled, rounds = None, np.inf, 0, 0
    while rounds < max_rounds:
        rounds += 1
        try:
            idx, q, theta, _, _ = face(free)
        except SolverError:
            break
        Cq, Cp = (C[:, idx] @ np.column_stack([q, np.maximum(q, 0.0)])).T  # face and clipped forces
        g = Cq + s - h * theta
        leave = idx[q < 0]
        join = np.flatnonzero(~free & (g < -rtol * _violation_scale(Cp, s, h, theta)))
        count = leave.size + join.size
        if count < best_count:
            best, best_count, stalled = idx[q > 0], count, 0
        else:
            stalled += 1
        if count == 0 or stalled >= stall:
            break
        free = free.copy()
        free[leave] = False
        free[join] = True
        if not free.any():
            break
    return best, rounds


def solve_load_distribution(C, s, h, torque: float, active=None, *, rtol: float = 1e-11,
                            max_iter: int | None = None, label: str = "",
                            add_many: bool = True, pivoting: bool = True) -> LoadSolution:
    """Solve min ½pᵀCp + sᵀp s.t. p ≥ 0, hᵀp = T (see module docstring).

    ``C`` (n, n) m/N symmetric positive definite (symmetrised ½(C + Cᵀ) here), ``s`` (n,) m,
    ``h`` (n,) m all > 0, ``torque`` T > 0 (N m). ``active`` (bool (n,) or index array) is an
    optional warm-start guess of the loaded cells, e.g. from the previous roll position.
    ``rtol``: a gap g_j counts as negative when g_j < −rtol·max(|hθ|, |s|, |Cp|). ``label``
    (e.g. the roll position) is named in errors. ``add_many``: free half of the violated cells
    (the most violated) per iteration instead of one; each face minimiser visited still has a
    strictly lower objective, so termination is kept and far fewer factorisations are needed
    from a cold start. ``pivoting``: start with block principal pivoting (module docstring); the
    active-set method alone when False (the same solution). Raises :class:`SolverError` on bad input,
    a non-positive-definite block, or no convergence within ``max_iter`` (default 20 n + 100).
    """
    label = label or "load distribution"
    C, s, h = _check_inputs(C, s, h, torque, label)
    n = s.size
    max_iter = 20 * n + 100 if max_iter is None else int(max_iter)

    memo = {}

    def face(free):  # the last face is solved again by the warm start and the loop: reuse it
        key = free.tobytes()
        if key not in memo:
            memo.clear()
            memo[key] = _subproblem(C, s, h, torque, free, label)
        return memo[key]

    # feasible start: the minimiser of the warm-start face (after pivoting from it) clipped to
    # p ≥ 0 and scaled to hᵀp = T, else the single cell with the smallest rigid closure s/h
    # carrying all the torque
    p = np.zeros(n)
    pivots = 0
    if active is not None or pivoting:
        free = np.zeros(n, bool)
        if active is not None:
            free[np.asarray(active)] = True
        if not free.any():
            free[int(np.argmin(s / h))] = True
        if pivoting:
            start, pivots = _principal_pivoting(face, C, s, h, free, rtol)
            if start is not None and start.size:
                free[:] = False
                free[start] = True
        idx, q, _, _, _ = face(free)
        q = np.maximum(q, 0.0)
        ht = float(h[idx] @ q)
        if ht > 0:
            p[idx] = q * (torque / ht)
    if not np.any(p > 0):
        j = int(np.argmin(s / h))
        p[j] = torque / h[j]
    free = p > 0

    iterations = 0
    added = np.zeros(0, dtype=int)  # the cells freed by the last batch (retried one by one)
    while True:
        iterations += 1
        if iterations > max_iter:
            raise SolverError(f"{label}: active-set method did not converge in {max_iter} iterations "
                              f"({int(free.sum())} loaded cells of {n})")
        try:
            idx, q, theta, ha, dq = face(free)
        except SolverError:
            if added.size <= 1:
                raise
            # a batch of dependent cells (e.g. coincident ones) makes the block singular: keep
            # only the most violated of them, as the one-cell method would
            free[added[1:]] = False
            added = added[:1]
            continue
        added = np.zeros(0, dtype=int)
        if np.all(q >= 0):
            # a face minimiser with some forces exactly 0: those cells carry nothing, so they
            # leave the free set (their gap is 0, no violation) instead of a zero-length step
            p[:] = 0.0
            p[idx] = q
            free[idx[q <= 0]] = False
            Cp = C @ p
            g = Cp + s - h * theta
            scale = _violation_scale(Cp, s, h, theta)
            g_out = np.where(free, np.inf, g)
            viol = g_out < -rtol * scale
            if not viol.any():
                break
            # free the most violated cells at once (bounded batch keeps the descent monotone;
            # a single most-violated cell when few are violated, as in the textbook method)
            order = np.argsort(g_out)
            batch = max(1, int(viol.sum()) // 2) if add_many else 1
            added = order[:batch]
            free[added] = True
            continue
        # step from the feasible p toward q until the first free force reaches zero; that cell
        # (or those) leaves the free set. Newly freed cells sit at p = 0, so a zero step just
        # drops the offending one.
        pf = p[idx]
        neg = q < 0
        ratios = pf[neg] / (pf[neg] - q[neg])
        alpha = float(np.min(ratios))
        p[idx] = pf + alpha * (q - pf)
        block = idx[neg][ratios <= alpha + 1e-14]
        p[block] = 0.0
        free[block] = False
        p[~free] = 0.0
        p[p < 0] = 0.0
        if not free.any():  # cannot happen in exact arithmetic (hᵀp = T > 0); guard rounding
            j = int(np.argmin(s / h))
            p[j] = torque / h[j]
            free[j] = True

    torque_res = abs(float(h @ p) - torque) / torque
    gmin = float(np.min(g))
    compl = float(np.max(np.abs(p * g))) / max(float(np.max(p)) * scale, 1e-300)
    kkt = max(-gmin / scale if scale > 0 else 0.0, compl)
    if torque_res > 1e-9:
        raise SolverError(f"{label}: torque balance violated after convergence (relative {torque_res:.2e})")
    dp = np.zeros(n)
    dp[idx] = dq
    return LoadSolution(p=p, theta=float(theta), gap=g, active=p > 0, iterations=iterations + pivots,
                        angular_stiffness=ha, dp_dtheta=dp, torque_residual=torque_res, kkt_residual=kkt)
