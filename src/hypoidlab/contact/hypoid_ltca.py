"""Hypoid loaded tooth contact analysis: the hypoid-specific glue around the general LTCA engine.

The engine (:mod:`hypoidlab.contact.ltca`, :mod:`~hypoidlab.contact.separation`,
:mod:`~hypoidlab.contact.solver`) is general 3-D. This module adds what a hypoid pair needs:

* **Tooth numbering of a member whose body z axis opposes its running sense.** A hypoid pinion's
  body z points from its apex to its heel (docs/conventions.md) while it runs about the opposite
  sense (``running_senses`` of :mod:`hypoidlab.geometry.hypoid.machine`). Tooth k of the body
  frame then has the running phase φ1 − 2πk/z1, not φ1 + 2πk/z1 as the engine's tooth tracking
  assumes. :class:`HypoidLTCAModel` maps the engine's *logical* tooth index j (phase
  φ1 + 2πj/z1) to the body tooth k = σ j with σ = sign(a1 · M1 e_z) (a1 running axis, M1 the
  body pose) — for σ = +1 it is the engine unchanged.
* **Pairs in potential contact.** After the loads are solved, the nearest untracked teeth on
  both sides of the tracked window are checked at every position: their rigid closure
  min_k s_k/h_k (rad) must exceed the rigid approach θ of the largest load, otherwise the pair
  could touch and the run stops naming the position and load (increase ``n_pairs``).
* **Edge contact.** Loaded cells on the edges of the pinion grid (root = lowest point the
  mating tip reaches, tip = face cone, toe, heel) and loaded pinion nodes whose normal line meets
  the gear flank on its boundary (gear root, tip, toe, heel; the engine's ``PairGap.edge``) are
  edge contacts; their force is stored per edge. Where a grid edge is *not* the real tooth
  boundary (the flank grid was truncated, :class:`FlankBoundary`), load on it means contact
  beyond the modelled tooth: :class:`HypoidLTCAError` names the load, the position and the edge.
* **Contact pattern** on the gear's projected tooth plane (axial plane coordinates of the gear
  body frame, or (L, h) along/normal to the pitch generatrix when the gear blank is given,
  :func:`hypoidlab.geometry.hypoid.tca.projected_coordinates`): the gear point met by every
  pinion node, and the cell pressures p_k / A_k (A_k the tributary area of the pinion node).
* **CED from the contact displacements** (Wang et al. 2024, "Comparison of meshing
  characteristics and dynamic behavior of hypoid gear drive under different load conditions",
  Adv. Mech. Eng. 16, doi 10.1177/16878132241261471, eqs. 7–10: elastic displacement of the
  meshing points = actual displacement minus the rigid-rotation displacement at the actual member
  angles). :func:`load_centre_displacements` evaluates the elastic displacement field of both
  members, w(x) = Σ_l C(x, l) p_l, at the load centre c_a of every loaded pair (FE influence
  numbers interpolated at the parameters of c_a on both flanks, Boussinesq half-space read out
  over a cell-sized box at c_a), and the pairs are combined by their torque shares:

      CED_contact = λ_g Σ_a (T_a/T) w_a/h_a,

  against the transmission-error CED of the engine, CED_TE = λ_g θ. With the unloaded separation
  s_a and the loaded gap g_a = w_a + s_a − h_a θ at c_a, exactly

      CED_contact/CED_TE − 1 = −Σ_a (T_a/T) s_a/(h_a θ) + Σ_a (T_a/T) g_a/(h_a θ):

  pairs that share the load while their load centre still had an unloaded separation deflect
  less than the mesh approaches (physics), and the cell model closes the gap only at its cell
  points (discretisation; large at light load where the Hertzian patch is narrower than a cell).
  Kept as diagnostics: the patch average CED_node = Σ_k p_k w_k/|F| over the loaded cells
  (w_k = (C p)_k = h_k θ − s_k), which obeys CED_node/CED_TE = (1 − σ)/(1 − μ) exactly with
  σ = Σ_k p_k s_k/(T θ) and the torque mismatch μ = (T − |F| λ_g)/T; and the deepest loaded cell,
  CED_peak = λ_g max_k (w_k/h_k), which equals CED_TE to rounding because the rigid contact cell
  has s = 0 (a kinematic consistency check, not an independent measurement).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from .boussinesq import flank_cells, patch_mean_integral, rectangle_integral
from .ltca import (
    BeyondFlankError,
    LTCAModel,
    MemberCompliance,
    RollResult,
    _interp2,
    bilinear_weights,
    roll_loop,
)
from .separation import MemberPlacement, PairGeometry, closure_field
from .solver import SolverError

#: edges of the contact problem, in the order of the ``edge`` dimension of the artefact
EDGES = ("pinion_root", "pinion_tip", "pinion_toe", "pinion_heel",
         "gear_root", "gear_tip", "gear_toe", "gear_heel")


class HypoidLTCAError(RuntimeError):
    """The hypoid LTCA failed at a named (load, position): no convergence, a pair outside the
    tracked window could touch, or contact beyond the modelled tooth boundary."""


def tooth_sense(place: MemberPlacement) -> int:
    """σ = sign(a · M e_z): +1 if the body z axis points along the running-sense axis."""
    d = float(np.asarray(place.axis) @ np.asarray(place.mount)[:, 2])
    if abs(d) < 1e-9:
        raise ValueError("tooth_sense: the body z axis is not along the axis of rotation")
    return 1 if d > 0 else -1


@dataclass(frozen=True)
class FlankBoundary:
    """Which edges of the flank grids are the real tooth boundary (True) and which are a
    truncation of the grid (False; load there = contact beyond the modelled tooth)."""

    real: dict = field(default_factory=lambda: {e: True for e in EDGES})

    def __post_init__(self):
        unknown = set(self.real) - set(EDGES)
        if unknown:
            raise ValueError(f"FlankBoundary: unknown edges {sorted(unknown)} (allowed {list(EDGES)})")

    def is_real(self, edge: str) -> bool:
        return bool(self.real.get(edge, True))


class HypoidLTCAModel(LTCAModel):
    """:class:`~hypoidlab.contact.ltca.LTCAModel` with body tooth numbering of either sense and a
    record of the geometry and loaded solution of every roll position (for the pattern, the
    edge detection and the node-based CED)."""

    def __init__(self, geometry: PairGeometry, pinion_compliance: MemberCompliance,
                 gear_compliance: MemberCompliance, contact: np.ndarray, **kw):
        super().__init__(geometry, pinion_compliance, gear_compliance, contact, **kw)
        self.sense = tooth_sense(geometry.pin_place)
        self.record = False
        self.positions: list = []
        self.results: dict = {}

    def teeth_at(self, phi1: float, phi_centre: float) -> list[int]:
        return [self.sense * j for j in super().teeth_at(phi1, phi_centre)]

    def position(self, phi1: float, phi_centre: float):
        pos = super().position(phi1, phi_centre)
        if self.record:
            self.positions.append(pos)
        return pos

    def solve(self, pos, torque: float, warm=None, pairs=None, label: str = ""):
        res = super().solve(pos, torque, warm, pairs, label)
        if self.record and pairs is None:
            self.results[(len(self.positions) - 1, float(torque))] = res
        return res


@dataclass
class HypoidLTCAResult:
    """Roll loop of the engine plus the hypoid post-processing (arrays load × roll × ...)."""

    roll: RollResult  # pinion_teeth holds the logical indices (phase φ1 + 2πj/z1)
    ced_node: np.ndarray  # (load, roll) m
    ced_node_peak: np.ndarray  # (load, roll) m
    separation_share: np.ndarray  # (load, roll) σ = Σ p s / (T θ)
    edge_force: np.ndarray  # (load, roll, edge) N
    contact_force: np.ndarray  # (load, roll, pair, nu, nv) N, pinion nodes
    contact_pressure: np.ndarray  # (load, roll, pair, nu, nv) Pa
    gear_point_body: np.ndarray  # (roll, pair, nu, nv, 3) m, gear body frame of the met point (NaN: none)
    gap: np.ndarray  # (roll, pair, nu, nv) m, unloaded separation (inf: cannot touch)
    untracked_closure: np.ndarray  # (roll,) rad, smallest closure of the untracked neighbours
    pinion_teeth: np.ndarray  # (roll, pair) body tooth numbers
    ced_contact: np.ndarray = None  # (load, roll) m, from the displacements at the load centres
    centre_approach: np.ndarray = None  # (load, roll, pair) m, w_a
    centre_separation: np.ndarray = None  # (load, roll, pair) m, s_a
    centre_gap: np.ndarray = None  # (load, roll, pair) m, w_a + s_a − h_a θ
    ced_separation_term: np.ndarray = None  # (load, roll) −Σ (T_a/T) s_a/(h_a θ)
    ced_gap_term: np.ndarray = None  # (load, roll) Σ (T_a/T) g_a/(h_a θ)
    pair_offset: np.ndarray = None  # (roll, pair) rad, min_k s_k/h_k: the pair's own TE below the mesh's
    ced_te_pairs: np.ndarray = None  # (load, roll) m, λ_g Σ_a (T_a/T)(θ − pair_offset_a)
    timing: dict = None  # wall/CPU s: geometry (once for all loads), solve (per load)

    @property
    def ced_te(self) -> np.ndarray:
        return self.roll.ced

    @property
    def ced_discrepancy(self) -> np.ndarray:
        """(CED_node − CED_TE) / CED_TE (patch average, secondary diagnostic)."""
        return (self.ced_node - self.roll.ced) / self.roll.ced

    @property
    def ced_contact_discrepancy(self) -> np.ndarray:
        """(CED_contact − CED_TE) / CED_TE = separation term + gap term (exactly)."""
        return (self.ced_contact - self.roll.ced) / self.roll.ced

    @property
    def ced_contact_pair_discrepancy(self) -> np.ndarray:
        """(CED_contact − CED_TE,pairs) / CED_TE,pairs: displacement-based CED against each loaded
        pair's own loaded-minus-unloaded TE, combined by the pairs' torque shares."""
        return (self.ced_contact - self.ced_te_pairs) / self.ced_te_pairs


def _edge_masks(shape: tuple[int, int]) -> dict[str, np.ndarray]:
    nu, nv = shape
    iu, iv = np.divmod(np.arange(nu * nv), nv)
    return {"pinion_root": iu == 0, "pinion_tip": iu == nu - 1, "pinion_toe": iv == 0,
            "pinion_heel": iv == nv - 1}


def _gear_edges(gap, model: LTCAModel, nodes: np.ndarray) -> dict[str, np.ndarray]:
    """Gear-boundary edge of each listed pinion node whose normal line meets the gear edge."""
    g = model.geo.gear
    (ulo, uhi), (vlo, vhi) = (g.u[0], g.u[-1]), (g.v[0], g.v[-1])
    tu = 1e-9 * (uhi - ulo)
    tv = 1e-9 * (vhi - vlo)
    e = gap.edge[nodes]
    u, v = gap.u_gear[nodes], gap.v_gear[nodes]
    return {"gear_root": e & (u <= ulo + tu), "gear_tip": e & (u >= uhi - tu),
            "gear_toe": e & (v <= vlo + tv), "gear_heel": e & (v >= vhi - tv)}


def untracked_closure(model: HypoidLTCAModel, phi1: float, phi2: float, logical: Sequence[int]) -> float:
    """Smallest rigid closure (rad, gear angle) of the two teeth just outside the tracked window
    at (φ1, φ2): the gear rotation that would bring them into contact. +inf if they cannot."""
    geo = model.geo
    out = np.inf
    for j in (max(logical) + 1, min(logical) - 1):
        k = model.sense * j
        gap = geo.pair_gap(k, phi1, phi2)
        out = min(out, geo._closure(gap))
    return float(out)


# ---------------------------------------------------------------------------------------------
# CED from the elastic displacement at each pair's load centre
# ---------------------------------------------------------------------------------------------
def half_space_factor(model: LTCAModel, cells=None) -> float:
    """K = Σ(1 − ν²)/(πE) of both bodies, recovered from the far field of the model's contact
    compliance (there C_ij = K/2 (I_ij/A_j + I_ji/A_i) with the cell-centre integral I of
    :func:`hypoidlab.contact.boussinesq.rectangle_integral`, Johnson 1985 §3.2); ``cells`` the
    model's :func:`~hypoidlab.contact.boussinesq.flank_cells` (computed when not given)."""
    cells = flank_cells(model.geo.pinion, model.geo.shear) if cells is None else cells
    w, h = cells.width, cells.height
    i, j = 0, w.size - 1  # opposite corners of the grid: beyond any near-field averaging
    Iij = rectangle_integral(0.0, 0.0, *cells.offsets(i, j), w[j], h[j]) / (w[j] * h[j])
    Iji = rectangle_integral(0.0, 0.0, *cells.offsets(j, i), w[i], h[i]) / (w[i] * h[i])
    return float(2.0 * model.contact[i, j] / (Iij + Iji))


def load_centre_displacements(model: LTCAModel, pos, res, K: float | None = None, cells=None):
    """Elastic approach of both members at the load centre of every loaded pair (arrays (n_pairs,)).

    The paper's CED (Wang et al. 2024, eqs. 7–10) is the displacement of the meshing point that
    is not rigid rotation: actual minus rigid-rotation displacement of both members' contact
    points. Here, for pair a with force F_a = Σ_{k∈a} p_k:

    * its load centre c_a = Σ p_k r_k / F_a and normal n_a = Σ p_k n_k/|Σ p_k n_k|; the line
      c_a + t n_a is projected on both flank splines (pinion and gear parameters of c_a);
    * w_a = the normal displacement of both members at c_a from the solved forces of every pair
      and the compliance of the model evaluated *at that point* (not at a grid node): pinion and
      gear bulk FE influence numbers interpolated bilinearly at the parameters of c_a on each flank
      (tooth offsets as in the engine), plus the half-space (Boussinesq) displacement of the pair's
      own loaded cells averaged over a cell-sized patch centred at c_a (the read-out the engine's
      collocation uses, Johnson 1985 §3.2, exact mean :func:`patch_mean_integral`);
    * h_a = (a_2 × (c_a − o_2))·n_a, and the unloaded separation s_a along n_a between the two
      flank splines at c_a (geometry, from the rigid TCA position).

    Returns (force, w, h, s, gap) with gap = w + s − h θ, the loaded gap at c_a (≈ 0 when the load
    centre lies inside the contact patch; the identity w = h θ − s + gap is exact by definition).
    Pairs without load have NaN."""
    geo = model.geo
    npair = model.n_pairs
    p, pa, na = res.solution.p, res.cells_pair, res.cells_node
    theta = res.solution.theta
    on = p > 0
    p, pa, na = p[on], pa[on], na[on]
    r = np.array([pos.gaps[a].point[k] for a, k in zip(pa, na)]).reshape(-1, 3)
    n = np.array([pos.gaps[a].normal[k] for a, k in zip(pa, na)]).reshape(-1, 3)
    ug = np.array([pos.gaps[a].u_gear[k] for a, k in zip(pa, na)])
    vg = np.array([pos.gaps[a].v_gear[k] for a, k in zip(pa, na)])
    cells = flank_cells(geo.pinion, geo.shear) if cells is None else cells  # geometry: callers pass it once
    if K is None:
        K = half_space_factor(model, cells)
    pin = geo.pinion
    out = {k: np.full(npair, np.nan) for k in ("F", "w", "h", "s", "gap")}
    a2, o2 = geo.gear_place.axis, geo.gear_place.centre
    for A in np.unique(pa):
        sel = pa == A
        FA = float(p[sel].sum())
        c = (p[sel, None] * r[sel]).sum(0) / FA
        nv = (p[sel, None] * n[sel]).sum(0)
        nA = nv / np.linalg.norm(nv)
        kp, kg = pos.pinion_teeth[A], pos.gear_teeth[A]
        # both flanks along the normal line through c_a (body frames of the pair's teeth)
        Pp = geo.pin_place.to_body(c[None], pos.phi1, kp)
        npb = geo.pin_place.to_body(nA[None], pos.phi1, kp, vector=True)
        tp, up, vp, _ = geo.pin_surface.intersect(Pp, npb)
        Pg = geo.gear_place.to_body(c[None], pos.phi2, kg)
        ngb = geo.gear_place.to_body(nA[None], pos.phi2, kg, vector=True)
        tg, uga, vga, _ = geo.surface.intersect(Pg, ngb)
        w = 0.0
        ip, wp = bilinear_weights(model.cp.u, model.cp.v, up, vp)
        ig, wg = bilinear_weights(model.cg.u, model.cg.v, uga, vga)
        for B in np.unique(pa):
            sb = pa == B
            Cp = model.cp.block(kp - pos.pinion_teeth[B])
            if Cp is not None:
                w += float(_interp2(Cp, ip, wp, model._pin_idx[na[sb]], model._pin_w[na[sb]])[0] @ p[sb])
            Cg = model.cg.block(kg - pos.gear_teeth[B])
            if Cg is not None:
                igb, wgb = bilinear_weights(model.cg.u, model.cg.v, ug[sb], vg[sb])
                w += float(_interp2(Cg, ig, wg, igb, wgb)[0] @ p[sb])
        # half-space part: the pair's own cells, read out over a cell-sized patch centred at c_a
        iw, ww = bilinear_weights(pin.u, pin.v, up, vp)
        origin, e_s, e_t = (ww[0] @ getattr(cells, f)[iw[0]] for f in ("position", "e_s", "e_t"))
        e_s /= np.linalg.norm(e_s)
        e_t -= (e_t @ e_s) * e_s
        e_t /= np.linalg.norm(e_t)
        wc, hc = float(ww[0] @ cells.width[iw[0]]), float(ww[0] @ cells.height[iw[0]])
        src = na[sel]
        X, Y = cells.relative(origin, e_s, e_t, src)
        I = patch_mean_integral(0.0, 0.0, wc, hc, X, Y, cells.width[src], cells.height[src])
        w += float(K * (I / (cells.width[src] * cells.height[src])) @ p[sel])
        h = float(np.cross(a2, c - o2) @ nA)
        s_un = float(tg[0] - tp[0])
        out["F"][A], out["w"][A], out["h"][A], out["s"][A] = FA, w, h, s_un
        out["gap"][A] = w + s_un - h * theta
    return out["F"], out["w"], out["h"], out["s"], out["gap"]


def run_hypoid_ltca(model: HypoidLTCAModel, torques: Sequence[float], n_roll: int,
                    boundary: FlankBoundary = FlankBoundary(), phi_centre: float | None = None,
                    single_pair: bool = False, kkt_tol: float = 1e-8, cycles: int = 1,
                    progress: Callable[[int, str], None] | None = None) -> HypoidLTCAResult:
    """LTCA over one mesh cycle of ``n_roll`` positions at every gear torque (N m).

    Runs :func:`hypoidlab.contact.ltca.roll_loop` and then, per (load, position): checks the
    torque balance (≤ 1e-9 relative, also enforced by the solver) and complementarity
    (``kkt_tol``), edge contact, contact beyond truncated grid edges (``boundary``), and that no
    untracked pair could touch; computes the CED from the displacements at the pairs' load
    centres (:func:`load_centre_displacements`, half-space read-out averaged exactly over a
    cell-sized box), the patch-averaged node CED and the pressures. Raises :class:`HypoidLTCAError`
    naming the load and the position. ``timing`` of the result: wall and CPU seconds of the
    geometry (rigid TCA, cells, compliance and untracked-pair check of every position, once for
    all loads) and of the solves of each load (load distribution and its post-processing)."""
    torques = np.asarray(torques, float)
    model.record, model.positions, model.results = True, [], {}
    model._phi2_last = None
    try:
        rr = roll_loop(model, torques, n_roll, cycles=cycles, phi_centre=phi_centre,
                       single_pair=single_pair, progress=progress)
    except BeyondFlankError as exc:
        raise HypoidLTCAError(f"hypoid LTCA: {exc}") from exc
    except SolverError as exc:
        raise HypoidLTCAError(f"hypoid LTCA did not converge: {exc}") from exc
    except RuntimeError as exc:  # unloaded geometry: the same at every load
        raise HypoidLTCAError(f"hypoid LTCA rigid contact failed (unloaded, so at every gear torque "
                              f"{', '.join(f'{T:.6g}' for T in torques)} N m): {exc}") from exc
    finally:
        model.record = False
    nl, nr = rr.emf.shape
    npair = model.n_pairs
    shp = model.geo.pinion.shape
    area = model.geo.pinion.area.reshape(-1)
    pin_edges = _edge_masks(shp)
    ced_node = np.zeros((nl, nr))
    ced_peak = np.zeros((nl, nr))
    sigma = np.zeros((nl, nr))
    edge_force = np.zeros((nl, nr, len(EDGES)))
    pressure = np.zeros_like(rr.force_map)
    gear_pt = np.full((nr, npair, *shp, 3), np.nan)
    gap_arr = np.full((nr, npair, *shp), np.inf)
    closure_out = np.full(nr, np.inf)
    c_w, c_s, c_g = (np.full((nl, nr, npair), np.nan) for _ in range(3))
    ced_contact, ced_pairs = np.zeros((nl, nr)), np.zeros((nl, nr))
    term_s, term_g = np.zeros((nl, nr)), np.zeros((nl, nr))
    offset = np.full((nr, npair), np.nan)
    theta_max = rr.theta.max(axis=0)
    surf = model.geo.surface
    cells = flank_cells(model.geo.pinion, model.geo.shear)
    K = half_space_factor(model, cells)
    geo_clock = np.array(rr.timing["geometry"], float)
    solve_clock = np.array(rr.timing["solve"], float)
    for j, pos in enumerate(model.positions):
        where = f"pinion angle {pos.phi1:.6g} rad (roll position {j})"
        logical = [model.sense * k for k in pos.pinion_teeth]
        t0 = (time.perf_counter(), time.process_time())
        closure_out[j] = untracked_closure(model, pos.phi1, pos.phi2, logical)
        geo_clock += (time.perf_counter() - t0[0], time.process_time() - t0[1])
        if closure_out[j] <= theta_max[j]:
            il = int(np.argmax(rr.theta[:, j]))
            raise HypoidLTCAError(
                f"hypoid LTCA at {where}, gear torque {torques[il]:.6g} N m: a tooth pair outside the "
                f"{npair} tracked pairs could touch (closure {closure_out[j]:.3e} rad <= approach "
                f"{theta_max[j]:.3e} rad); increase n_pairs")
        for a, g in enumerate(pos.gaps):
            S, _, _ = surf.evaluate(g.u_gear, g.v_gear)  # NaN where the normal line misses the flank
            gear_pt[j, a] = np.where(np.isfinite(g.s)[:, None], S, np.nan).reshape(*shp, 3)
            gap_arr[j, a] = g.s.reshape(shp)
            q = closure_field(g.s, g.h)
            if np.isfinite(q).any():  # the gear rotation that closes this pair alone: its own unloaded TE
                offset[j, a] = float(q.min())
        for il, T in enumerate(torques):
            t0 = (time.perf_counter(), time.process_time())
            res = model.results[(j, float(T))]
            sol = res.solution
            lab = f"hypoid LTCA at {where}, gear torque {T:.6g} N m"
            if sol.torque_residual > 1e-9:
                raise HypoidLTCAError(f"{lab}: torque balance {sol.torque_residual:.2e} > 1e-9")
            if sol.kkt_residual > kkt_tol:
                raise HypoidLTCAError(f"{lab}: complementarity residual {sol.kkt_residual:.2e} > {kkt_tol}")
            p = sol.p
            loaded = p > 0
            pa, na = res.cells_pair, res.cells_node
            s = np.array([pos.gaps[a].s[k] for a, k in zip(pa, na)])
            h = np.array([pos.gaps[a].h[k] for a, k in zip(pa, na)])
            w = sol.gap - s + h * sol.theta
            fmag = float(np.linalg.norm(res.force))
            ced_node[il, j] = float(p @ w) / fmag
            ced_peak[il, j] = res.lambda_gear * float(np.max((w / h)[loaded]))
            sigma[il, j] = float(p @ s) / (T * sol.theta)
            _, wA, hA, sA, gA = load_centre_displacements(model, pos, res, K, cells)
            c_w[il, j], c_s[il, j], c_g[il, j] = wA, sA, gA
            TA = np.bincount(pa, weights=p * h, minlength=npair)  # pair torques
            ok = np.isfinite(wA)
            share = TA[ok] / T
            ced_contact[il, j] = res.lambda_gear * float(share @ (wA[ok] / hA[ok]))
            ced_pairs[il, j] = res.lambda_gear * float(share @ (sol.theta - offset[j, ok]))
            term_s[il, j] = -float(share @ (sA[ok] / (hA[ok] * sol.theta)))
            term_g[il, j] = float(share @ (gA[ok] / (hA[ok] * sol.theta)))
            for e, name in enumerate(EDGES[:4]):
                on = loaded & pin_edges[name][na]
                edge_force[il, j, e] = float(p[on].sum())
            for a in np.unique(pa[loaded]):
                sel = loaded & (pa == a)
                ge = _gear_edges(pos.gaps[a], model, na[sel])
                for name, m in ge.items():
                    edge_force[il, j, EDGES.index(name)] += float(p[sel][m].sum())
            for e, name in enumerate(EDGES):
                if edge_force[il, j, e] > 0 and not boundary.is_real(name):
                    raise HypoidLTCAError(
                        f"{lab}: contact beyond the modelled tooth boundary at the {name.replace('_', ' ')} "
                        f"({edge_force[il, j, e]:.4g} N on a truncated grid edge); extend the flank grid")
            solve_clock[il] += (time.perf_counter() - t0[0], time.process_time() - t0[1])
        pressure[:, j] = rr.force_map[:, j] / area.reshape(shp)
    teeth_body = rr.pinion_teeth.copy()
    rr.pinion_teeth = model.sense * rr.pinion_teeth  # logical numbering for contact_ratio
    return HypoidLTCAResult(rr, ced_node, ced_peak, sigma, edge_force, rr.force_map, pressure, gear_pt,
                            gap_arr, closure_out, teeth_body, ced_contact, c_w, c_s, c_g, term_s, term_g,
                            offset, ced_pairs, timing={"geometry": geo_clock, "solve": solve_clock})


def projected_plane(points_body: np.ndarray, gear_blank=None) -> np.ndarray:
    """Coordinates (…, 2) of gear body points on the gear's projected tooth plane (m).

    Without a blank: (z, R), the axial coordinate and the radius of the body frame (the axial
    plane through the point, rotated into one plane). With a gear blank (an object with
    ``delta``, ``z_m``, ``r_m``, e.g. :class:`hypoidlab.geometry.hypoid.machine.MemberBlank`):
    (L, h) of :func:`hypoidlab.geometry.hypoid.tca.projected_coordinates`, L along the pitch
    generatrix from the calculation point toward the heel, h toward the tip."""
    p = np.asarray(points_body, float)
    if gear_blank is None:
        return np.stack([p[..., 2], np.hypot(p[..., 0], p[..., 1])], axis=-1)
    from ..geometry.hypoid.tca import projected_coordinates

    return projected_coordinates(gear_blank, p)


def pattern_extent(pressure: np.ndarray, plane: np.ndarray, threshold: float = 0.0):
    """Extent of the contact pattern of one load over the cycle on the projected plane.

    ``pressure`` (roll, pair, nu, nv) Pa, ``plane`` (roll, pair, nu, nv, 2) m. Returns
    (lo, hi) arrays (2,) of the coordinates of the loaded nodes (pressure > threshold), NaN when
    nothing is loaded."""
    m = pressure > threshold
    if not m.any():
        return np.full(2, np.nan), np.full(2, np.nan)
    pts = plane[m]
    return pts.min(0), pts.max(0)


def mesh_cycle_fluctuation(values: np.ndarray, z_pinion: int, pinion_speed: float, cycles: int = 1):
    """Dominant fluctuation frequency (Hz) of a signal sampled uniformly over ``cycles`` mesh
    cycles at pinion speed ω1 (rad/s): the largest non-zero DFT bin. A mesh cycle lasts
    2π/(z1 ω1), so a signal periodic with the mesh has its peak at k = cycles."""
    x = np.asarray(values, float) - np.mean(values)
    spec = np.abs(np.fft.rfft(x))
    k = int(np.argmax(spec[1:]) + 1)
    duration = cycles * 2 * np.pi / (z_pinion * pinion_speed)
    return k / duration


__all__ = ["EDGES", "FlankBoundary", "HypoidLTCAError", "HypoidLTCAModel", "HypoidLTCAResult",
           "mesh_cycle_fluctuation", "pattern_extent", "projected_plane", "run_hypoid_ltca",
           "tooth_sense", "untracked_closure"]
