"""Verify the spur FE-LTCA mesh stiffness against independent analytical references.

Reads the spur geometry, the meshing artefact of the LTCA and the one computed on the refined FE
mesh; evaluates the potential energy method (with the Sainsot et al. fillet foundation), the
Kuang & Yang tooth stiffness and ISO 6336-1 c′/c_γα at the LTCA roll positions; writes the curves
and the acceptance numbers (with ``passed_*`` flags) to one artefact and prints them as a table on
stderr. The stage never fails on a missed acceptance limit; the tests assert them.

Acceptance numbers (docs/verification_spur.md):
  * mean FE mesh stiffness vs potential energy and vs ISO c_γα b: relative difference;
  * FE single-pair stiffness along the path vs Kuang & Yang: Pearson correlation, mean difference;
  * single/double contact boundaries of the FE load sharing vs the contact-ratio boundaries,
    error as a fraction of the mesh period;
  * mean TVMS of the base vs the refined FE mesh (convergence).

Diagnostics without a limit explain the potential-energy comparison, among them the coupled
potential energy method: the classical pair compliances plus the neighbour-tooth cross compliance
of a whole-gear plane FE of each member (``reference.plane_fe``, section ``coupling``).
"""

from __future__ import annotations

import functools
import json
import math
import sys

import numpy as np

from ..io import ArtefactError
from ..meshing import load_index, load_or_largest
from ._common import ACCEPTANCE_FLAGS

REFERENCES = (
    "Yang & Lin 1987 J. Mech. Transm. Autom. Des. 109:189; Tian 2004 MSc thesis U. Alberta; "
    "Chaari et al. 2009 Eur. J. Mech. A/Solids 28:461; Sainsot, Velex & Duverger 2004 J. Mech. Des. "
    "126:748; Kuang & Yang 1992 ASME DE-Vol. 43-1; ISO 6336-1:2019 clause 9; Timoshenko & Goodier "
    "1970 Theory of Elasticity (plane stress/strain, annulus torsion)"
)

KIND = "spur-verification"


# ----------------------------------------------------------------------------------------------
# pure functions: verification numbers on arrays
# ----------------------------------------------------------------------------------------------
def relative_difference(value, reference) -> float:
    """(value − reference)/reference."""
    value, reference = float(value), float(reference)
    if reference == 0 or not np.isfinite(reference):
        raise ValueError(f"relative difference against a reference of {reference}")
    return value / reference - 1.0


def pearson(a, b) -> float:
    """Pearson correlation coefficient of two equally long samples (nan if either is constant)."""
    a, b = np.asarray(a, float).ravel(), np.asarray(b, float).ravel()
    if a.size != b.size or a.size < 3:
        raise ValueError(f"pearson: need two samples of equal length >= 3, got {a.size}, {b.size}")
    da, db = a - a.mean(), b - b.mean()
    den = math.sqrt(float(np.sum(da * da) * np.sum(db * db)))
    return float(np.sum(da * db) / den) if den > 0 else float("nan")


def circular_distance(a, b, period: float):
    """Smallest distance between angles ``a`` and ``b`` on a circle of length ``period``."""
    d = np.mod(np.asarray(a, float) - np.asarray(b, float), period)
    return np.minimum(d, period - d)


def count_boundaries(roll, counts, period: float) -> dict[str, np.ndarray]:
    """Roll positions where the number of pairs in contact rises (``"in"``) and falls (``"out"``).

    ``counts`` are sampled at the uniformly spaced ``roll`` positions of one periodic mesh cycle;
    a boundary between two samples is placed at their midpoint (resolution half a roll step).
    """
    roll = np.asarray(roll, float)
    counts = np.asarray(counts)
    nxt = np.roll(counts, -1)
    step = period / roll.size
    mid = np.mod(roll + 0.5 * step, period)
    return {"in": mid[nxt > counts], "out": mid[nxt < counts]}


def share_crossings(roll, share, threshold: float, period: float, teeth=None) -> dict[str, np.ndarray]:
    """Roll positions where a pair's load share crosses ``threshold`` upward (``"in"``) or
    downward (``"out"``), located by linear interpolation between samples (mod ``period``).

    ``share`` (roll × pair) over one periodic mesh cycle of uniform ``roll``. With ``teeth``
    (pinion tooth of each pair, per pair or roll × pair) the interval from the last sample to the
    first one of the next cycle is included too: tooth k at φ + period is tooth k + 1 at φ.
    """
    roll = np.asarray(roll, float)
    share = np.asarray(share, float)
    step = period / roll.size
    x = share - threshold
    out = {"in": [], "out": []}

    def add(r0, a, b):
        if (a > 0) == (b > 0):
            return
        out["in" if b > 0 else "out"].append(np.mod(r0 + step * a / (a - b), period))

    for j in range(share.shape[1]):
        for i in range(roll.size - 1):
            add(roll[i], x[i, j], x[i + 1, j])
    if teeth is not None:
        t = np.asarray(teeth)
        last, first = (t[-1], t[0]) if t.ndim == 2 else (t, t)
        for j, k in enumerate(last):
            nxt = np.flatnonzero(first == k + 1)
            if nxt.size:
                add(roll[-1], x[-1, j], x[0, nxt[0]])
    return {k: np.array(v) for k, v in out.items()}


def boundary_errors(fe: dict[str, np.ndarray], theory: dict[str, np.ndarray], period: float) -> dict:
    """Distances between the FE and the theoretical boundaries of each kind (``"in"``: a pair
    enters, ``"out"``: one leaves), as fractions of ``period``, both ways: for each theoretical
    boundary the nearest FE one, then for each FE boundary the nearest theoretical one (so a
    spurious FE entry or exit counts as an error too). inf where one side has no boundary of the
    kind and the other has. Returns ``{"in": array, "out": array}``."""
    out = {}
    for kind in ("in", "out"):
        th = np.asarray(theory[kind], float)
        got = np.asarray(fe[kind], float)
        if th.size == 0 and got.size == 0:
            out[kind] = np.zeros(0)
        elif th.size == 0 or got.size == 0:
            out[kind] = np.full(max(th.size, got.size), np.inf)
        else:
            out[kind] = np.concatenate([[circular_distance(t, got, period).min() / period for t in th],
                                        [circular_distance(g, th, period).min() / period for g in got]])
    return out


def assign_pair_positions(base_xi, in_contact, xi_start: float, xi_end: float, base_pitch: float):
    """Positions ξ (m from T1) of tracked pairs, given the position ``base_xi`` (per roll) of the
    contact of pinion tooth 0 and the FE in-contact mask (roll × pair).

    Each tracked pair is some pinion tooth k, ξ = base_xi + k p_b. k is chosen per pair as the
    integer that best explains its contact window: least total distance of its in-contact samples
    outside [ξ_A, ξ_E], plus the distance of a window start inside the cycle from ξ_A and of a
    window end inside the cycle from ξ_E (a pair that starts or stops carrying load within the
    cycle does so at an end of the path). Returns ξ (roll × pair, nan where not in contact) and k.
    """
    base_xi = np.asarray(base_xi, float)
    mask = np.asarray(in_contact, bool)
    n_roll = mask.shape[0]
    xi = np.full(mask.shape, np.nan)
    teeth = np.zeros(mask.shape[1], dtype=int)
    for j in range(mask.shape[1]):
        rows = np.flatnonzero(mask[:, j])
        if rows.size == 0:
            continue
        b = base_xi[rows]
        mid = 0.5 * (xi_start + xi_end)
        k0 = round((mid - b.mean()) / base_pitch)
        starts_inside = rows[0] > 0
        ends_inside = rows[-1] < n_roll - 1
        best = None
        for k in range(k0 - 3, k0 + 4):
            x = b + k * base_pitch
            score = float(np.sum(np.maximum(xi_start - x, 0) + np.maximum(x - xi_end, 0)))
            if starts_inside:
                score += abs(x[0] - xi_start)
            if ends_inside:
                score += abs(x[-1] - xi_end)
            if best is None or score < best[0]:
                best = (score, k)
        teeth[j] = best[1]
        xi[rows, j] = b + best[1] * base_pitch
    return xi, teeth


def theoretical_contacts(base_xi, xi_start: float, xi_end: float, base_pitch: float):
    """All pinion teeth k in contact at each roll: their positions ξ = base_xi + k p_b inside the
    path of contact. Returns ``(xi, mask)`` of shape (roll × n_teeth_window)."""
    base_xi = np.asarray(base_xi, float)
    k_lo = math.floor((xi_start - base_xi.max()) / base_pitch) - 1
    k_hi = math.ceil((xi_end - base_xi.min()) / base_pitch) + 1
    k = np.arange(k_lo, k_hi + 1)
    xi = base_xi[:, None] + k[None, :] * base_pitch
    tol = 1e-12 * base_pitch
    mask = (xi >= xi_start - tol) & (xi <= xi_end + tol)
    return xi, mask


def theoretical_boundaries(xi_start: float, xi_end: float, rb1: float, base_roll_offset: float,
                           period: float) -> dict[str, np.ndarray]:
    """Pinion angles (mod ``period``) where a pair enters (ξ = ξ_A) and leaves (ξ = ξ_E), for
    tooth contacts at ξ = r_b1 (φ + base_roll_offset) + k p_b."""
    return {"in": np.array([np.mod(xi_start / rb1 - base_roll_offset, period)]),
            "out": np.array([np.mod(xi_end / rb1 - base_roll_offset, period)])}


@functools.lru_cache(maxsize=8)
def _member_cross_compliance(gear, data, member, **kw):
    """:func:`hypoidlab.reference.plane_fe.member_cross_compliance`, cached on its (frozen,
    hashable) arguments: repeated verifications of one pair in a process reuse the plane models.
    The returned tables are shared; they are only read."""
    from ..reference import plane_fe as pf

    return pf.member_cross_compliance(gear, data, member, **kw)


def coupled_pem(pair, data, xi, in_contact, plane_strain: bool, coupling: dict) -> dict:
    """Diagnostic coupled potential energy method (``reference.plane_fe``): the classical pair
    compliances on the diagonal, the whole-gear plane-FE neighbour responses of both members
    between the loaded pairs, k = 1ᵀ C⁻¹ 1, for both plane states.

    ``pair``: SpurPair-like (members with the SpurGear attributes), ``data``: its PairData,
    ``xi``/``in_contact``: theoretical contacts (roll × consecutive pinion teeth), ``coupling``:
    the validated ``spur.verify.coupling`` section. Returns a dict of arrays and tables.
    """
    import time

    from ..reference import plane_fe as pf

    t0 = time.perf_counter()
    n_max = int(np.asarray(in_contact).sum(axis=1).max(initial=1))
    reach = max(2, n_max - 1)
    offsets = [o for o in range(-reach, reach + 1) if o != 0]
    members = {"pinion": pf.as_spur_gear(pair.pinion, "pinion"), "gear": pf.as_spur_gear(pair.gear, "gear")}
    cross = {}
    for plane in pf.PLANE_STATES:
        for tag, gear in members.items():
            cross[(tag, plane)] = _member_cross_compliance(
                gear, data, tag, plane=plane, refinement=coupling["refinement"],
                n_radii=coupling["n_radii"], offsets=tuple(offsets), patch=coupling["patch"] * gear.m)
    k_by_plane = {plane: pf.mesh_stiffness_coupled(data, xi, in_contact, cross[("pinion", plane)],
                                                   cross[("gear", plane)], plane_strain=plane_strain)[0]
                  for plane in pf.PLANE_STATES}
    mid = {tag: 0.5 * (cross[(tag, "stress")].radii[0] + cross[(tag, "stress")].radii[-1])
           for tag in members}
    mid_values = np.array([[[float(cross[(tag, plane)].at(o, mid[tag], mid[tag])) for o in offsets]
                            for plane in pf.PLANE_STATES] for tag in members])
    conv = np.full((2, 2), np.nan)
    if coupling["convergence"]:
        plane = coupling["plane"]
        for im, (tag, gear) in enumerate(members.items()):
            base = float(cross[(tag, plane)].at(1, mid[tag], mid[tag]))
            for ir, factor in enumerate((1.5, 2.0)):
                model = pf.gear_model(gear, plane=plane, refinement=factor * coupling["refinement"])
                fine = pf.cross_compliance(model, [mid[tag]], [1], coupling["patch"] * gear.m, tag)
                conv[im, ir] = float(fine.values[0, 0, 0]) / base - 1.0
    return {"cross": cross, "offsets": np.array(offsets), "k_by_plane": k_by_plane,
            "k": k_by_plane[coupling["plane"]], "mid_radius": np.array([mid[t] for t in members]),
            "mid_values": mid_values, "convergence": conv,
            "dof": np.array([cross[(t, "stress")].ndof for t in members]),
            "wall_time": time.perf_counter() - t0}


# ----------------------------------------------------------------------------------------------
# the stage
# ----------------------------------------------------------------------------------------------
def add_arguments(parser):
    from ._common import add_params_argument

    add_params_argument(parser, "spur.verify")
    parser.add_argument("--geometry", required=True, help="spur geometry artefact (geometry.nc)")
    parser.add_argument("--meshing", required=True, help="spur meshing artefact (meshing.nc)")
    parser.add_argument("--meshing-refined", required=True,
                        help="meshing artefact of the 1.5x refined FE mesh (meshing_refined.nc)")
    parser.add_argument("--out", required=True, help="output artefact (verification.nc)")


def _load_share(mesh, il: int) -> np.ndarray:
    """Share of the normal force per pair (roll × pair) at load index ``il``."""
    if "load_sharing" in mesh:
        return np.asarray(mesh["load_sharing"].values[il], float)
    forces = np.asarray(mesh["pair_force"].values[il], float)
    total = forces.sum(axis=1, keepdims=True)
    return np.divide(forces, total, out=np.zeros_like(forces), where=total > 0)


def _need(ds, names, source: str) -> None:
    missing = [n for n in names if n not in ds]
    if missing:
        raise ArtefactError(f"{source}: missing variable(s) {', '.join(missing)} needed by spur-verify")


def verify(pair, mesh, refined, params: dict):
    """All verification curves and numbers as an xarray Dataset (no I/O).

    ``pair``: SpurPair-like; ``mesh``/``refined``: meshing datasets; ``params``: the validated
    ``spur.verify`` section.
    """
    import xarray as xr

    from ..io import variable
    from ..meshing import mesh_period
    from ..reference import iso6336
    from ..reference import kuang_yang as ky
    from ..reference import potential_energy as pe

    _need(mesh, ["pair_stiffness"], "meshing artefact")
    data = pe.PairData.from_pair(pair)
    ps = params["plane_strain"]
    lim = params["limits"]
    z1 = int(mesh.attrs["z_pinion"])
    if z1 != data.pinion.z or int(mesh.attrs["z_gear"]) != data.gear.z:
        raise ArtefactError(f"meshing artefact is for z = {z1}/{mesh.attrs['z_gear']}, geometry for "
                            f"{data.pinion.z}/{data.gear.z}")
    if int(refined.attrs["z_pinion"]) != z1 or int(refined.attrs["z_gear"]) != data.gear.z:
        raise ArtefactError("refined meshing artefact is for another gear pair than the base one")
    period = mesh_period(z1)
    il = load_or_largest(mesh["load"].values, params["torque"], "meshing artefact",
                         " (config spur.verify.torque: a gear torque of the spur LTCA's loads)")
    torque = float(mesh["load"].values[il])
    il_ref = load_index(refined["load"].values, torque, "refined meshing artefact")
    roll = np.asarray(mesh["roll"].values, float)
    phi = roll + params["roll_offset"]

    # FE curves
    tvms = np.asarray(mesh["tvms"].values[il], float)
    share = _load_share(mesh, il)
    fe_pair = np.asarray(mesh["pair_stiffness"].values[il], float)
    in_fe = share > params["min_load_share"]
    n_fe = in_fe.sum(axis=1)

    # kinematics of tooth 0: ξ_0 = r_b1 (φ + θ_b1 + α_w)  (own derivation, docs/verification_spur.md)
    offset = data.pinion.theta_b + data.alpha_w
    base_xi = data.pinion.rb * (phi + offset)
    if "pinion_teeth" in mesh:
        # the LTCA names the pinion tooth of every tracked pair: ξ = ξ_0 + k p_b directly
        teeth_rp = np.asarray(mesh["pinion_teeth"].values)
        teeth_rp = teeth_rp if teeth_rp.ndim == 2 else np.broadcast_to(teeth_rp, in_fe.shape)
        xi_fe = np.where(in_fe, base_xi[:, None] + teeth_rp * data.base_pitch, np.nan)
        teeth = teeth_rp[0].astype(int)
        tooth_source = "pinion_teeth variable of the meshing artefact"
    else:
        xi_fe, teeth = assign_pair_positions(base_xi, in_fe, data.xi_start, data.xi_end, data.base_pitch)
        tooth_source = "inferred from the contact windows (assign_pair_positions)"
    on_path = np.isfinite(xi_fe) & (xi_fe >= data.xi_start) & (xi_fe <= data.xi_end)

    # references at the FE positions
    pem_pair = np.full(xi_fe.shape, np.nan)
    ky_pair = np.full(xi_fe.shape, np.nan)
    if on_path.any():
        pem_pair[on_path] = pe.single_pair_stiffness(data, xi_fe[on_path], plane_strain=ps)
        ky_pair[on_path] = ky.pair_stiffness(data, xi_fe[on_path])
    xi_th, in_th = theoretical_contacts(base_xi, data.xi_start, data.xi_end, data.base_pitch)
    pem_mesh, _ = pe.mesh_stiffness(data, xi_th, in_th, plane_strain=ps)
    pem_disc = pe.mesh_stiffness_shared_disc(data, xi_th, in_th, plane_strain=ps)
    cpl = coupled_pem(pair, data, xi_th, in_th, ps, params["coupling"])
    pem_coupled = cpl["k"]
    ky_mesh, _ = ky.mesh_stiffness(data, xi_th, in_th)
    n_th = in_th.sum(axis=1)
    if "line_load" not in mesh:
        raise ArtefactError("meshing artefact lacks 'line_load' (written by the spur-ltca stage)")
    line_load = float(mesh["line_load"].values[il])  # F_t/b of the compared load, N/m
    iso = iso6336.from_pair(data, line_load=line_load)

    # fine path grid
    xi_path = np.linspace(data.xi_start, data.xi_end, params["path_points"])
    k_path, comp = pe.single_pair_stiffness(data, xi_path, plane_strain=ps, components=True)
    ky_path = ky.pair_stiffness(data, xi_path)

    # numbers
    fe_mean = float(tvms.mean())
    pem_mean = float(pem_mesh.mean())
    d_pem = relative_difference(fe_mean, pem_mean)
    d_iso = relative_difference(fe_mean, iso.mesh)
    sel = on_path & np.isfinite(fe_pair) & (fe_pair > 0)
    if sel.sum() >= 3:
        corr = pearson(fe_pair[sel], ky_pair[sel])
        d_ky = relative_difference(fe_pair[sel].mean(), ky_pair[sel].mean())
    else:
        corr, d_ky = float("nan"), float("nan")
    b_th = theoretical_boundaries(data.xi_start, data.xi_end, data.pinion.rb,
                                  offset + params["roll_offset"], period)
    b_th = {k: np.mod(v, period) for k, v in b_th.items()}
    loads = np.asarray(mesh["load"].values, float)
    errs_by_load = []
    teeth_all = np.asarray(mesh["pinion_teeth"].values) if "pinion_teeth" in mesh else None
    for jl in range(loads.size):
        share_l = _load_share(mesh, jl)
        found = share_crossings(roll, share_l, params["min_load_share"], period, teeth_all)
        if found["in"].size == 0 or found["out"].size == 0:  # no crossing seen: pair counts
            counts = (share_l > params["min_load_share"]).sum(axis=1)
            found = count_boundaries(roll, counts, period)
        errs_by_load.append(boundary_errors(found, b_th, period))
    il_alt = (int(np.argmin(loads)) if params["alternation_torque"] is None
              else load_index(loads, params["alternation_torque"], "meshing artefact",
                              " (config spur.verify.alternation_torque)"))
    errs = errs_by_load[il_alt]
    alt_err = float(max(errs["in"].max(), errs["out"].max()))
    alt_by_load = np.array([max(e["in"].max(), e["out"].max()) for e in errs_by_load])
    # diagnosis of the PEM comparison (docs/verification_spur.md): the FE counterpart of the PEM
    # superposition (sum of the FE single-pair stiffnesses of the loaded pairs, each pair solved
    # alone, so no load on a neighbouring tooth), the reduction of the FE double-contact stiffness
    # against that sum (tooth-to-tooth coupling through the bodies), and means split by the
    # number of pairs in contact from the contact ratio
    fe_indep = np.where(in_fe & np.isfinite(fe_pair), fe_pair, 0.0).sum(axis=1)
    indep_mean = float(fe_indep.mean())
    d_indep = relative_difference(indep_mean, pem_mean)
    double = (n_fe >= 2) & (n_th >= 2)  # inside the geometric double contact, both pairs loaded
    coupling = (relative_difference(tvms[double].mean(), fe_indep[double].mean())
                if double.any() and fe_indep[double].mean() > 0 else float("nan"))
    d_pair = relative_difference(fe_pair[sel].mean(), pem_pair[sel].mean()) if sel.sum() else float("nan")
    counts = np.array([1, 2])

    def by_count(curve, n_of_roll):
        return np.array([float(curve[n_of_roll == n].mean()) if np.any(n_of_roll == n) else np.nan
                         for n in counts])
    coupled_mean = float(pem_coupled.mean())
    two = n_th == 2
    pem_double_coupling = (relative_difference(pem_coupled[two].mean(), pem_mesh[two].mean())
                           if two.any() else float("nan"))
    ref_mean = float(np.asarray(refined["tvms"].values[il_ref], float).mean())
    conv = relative_difference(ref_mean, fe_mean)
    resolution = 1.0 / roll.size

    def flag(ok):
        return variable(np.int8(bool(ok)), (), "1", "acceptance flag (1 = passed)", **ACCEPTANCE_FLAGS)

    v = variable
    dims_rp = ("roll", "pair")
    ds = xr.Dataset(
        {
            "fe_mesh_stiffness": v(tvms, ("roll",), "N m-1", "FE-LTCA mesh stiffness (secant tvms)"),
            "fe_pair_stiffness": v(fe_pair, dims_rp, "N m-1", "FE-LTCA single-pair stiffness"),
            "fe_load_sharing": v(share, dims_rp, "1", "FE-LTCA share of the normal force per pair"),
            "fe_pairs_in_contact": v(n_fe.astype(np.int32), ("roll",), "1",
                                     "number of pairs in contact (FE load sharing)"),
            "contact_position": v(xi_fe, dims_rp, "m",
                                  "contact position of the pair along the line of action from T1"),
            "pinion_tooth": v(teeth.astype(np.int32), ("pair",), "1",
                              "pinion tooth number of the tracked pair (tooth 0 symmetric about +y)"),
            "pem_pair_stiffness": v(pem_pair, dims_rp, "N m-1",
                                    "potential energy method single-pair stiffness at the FE positions"),
            "ky_pair_stiffness": v(ky_pair, dims_rp, "N m-1",
                                   "Kuang & Yang single-pair stiffness at the FE positions"),
            "pem_mesh_stiffness": v(pem_mesh, ("roll",), "N m-1", "potential energy method mesh stiffness"),
            "ky_mesh_stiffness": v(ky_mesh, ("roll",), "N m-1", "Kuang & Yang mesh stiffness"),
            "theory_pairs_in_contact": v(n_th.astype(np.int32), ("roll",), "1",
                                         "number of pairs in contact from the contact ratio"),
            "iso_single_stiffness": v(iso.single, (), "N m-1", "ISO 6336-1 single stiffness c' b"),
            "iso_mesh_stiffness": v(iso.mesh, (), "N m-1", "ISO 6336-1 mesh stiffness c_gamma_alpha b"),
            "iso_c_th": v(iso.c_th, (), "N m-2", "ISO 6336-1 theoretical single stiffness c'_th"),
            "iso_line_load": v(line_load, (), "N m-1", "nominal line load F_t/b of the compared load "
                               "(ISO 6336-1 scales c' by (F_t/b / 100 N/mm)^0.25 below 100 N/mm)"),
            "path_position": v(xi_path, ("path",), "m", "position along the path of contact from T1"),
            "path_roll": v((xi_path - data.xi_start) / data.pinion.rb, ("path",), "rad",
                           "pinion roll angle since the start of contact of the pair"),
            "pem_single_path": v(k_path, ("path",), "N m-1", "potential energy single-pair stiffness"),
            "ky_single_path": v(ky_path, ("path",), "N m-1", "Kuang & Yang single-pair stiffness"),
            "fe_mean_mesh_stiffness": v(fe_mean, (), "N m-1", "mean FE mesh stiffness"),
            "fe_refined_mean_mesh_stiffness": v(ref_mean, (), "N m-1",
                                                "mean FE mesh stiffness, refined FE mesh"),
            "pem_mean_mesh_stiffness": v(pem_mean, (), "N m-1", "mean potential energy mesh stiffness"),
            "ky_mean_mesh_stiffness": v(float(ky_mesh.mean()), (), "N m-1",
                                        "mean Kuang & Yang mesh stiffness"),
            "mesh_difference_pem": v(d_pem, (), "1", "mean FE mesh stiffness / potential energy - 1"),
            "mesh_difference_iso": v(d_iso, (), "1", "mean FE mesh stiffness / ISO c_gamma_alpha b - 1"),
            "fe_independent_pairs_stiffness": v(fe_indep, ("roll",), "N m-1",
                                                "sum of the FE single-pair stiffnesses of the loaded "
                                                "pairs (FE counterpart of the PEM superposition)"),
            "pem_mesh_stiffness_shared_disc": v(pem_disc, ("roll",), "N m-1",
                                                "potential energy mesh stiffness with the disc twist "
                                                "shared by the loaded teeth (diagnostic estimate)"),
            "pem_mean_mesh_stiffness_shared_disc": v(float(pem_disc.mean()), (), "N m-1",
                                                     "mean of pem_mesh_stiffness_shared_disc"),
            "mesh_difference_pem_shared_disc": v(relative_difference(fe_mean, pem_disc.mean()), (), "1",
                                                 "mean FE mesh stiffness / mean PEM with shared disc "
                                                 "twist - 1 (diagnostic, no limit)"),
            "disc_torsion_compliance": v(np.array([pe.disc_torsion_compliance(data.pinion),
                                                   pe.disc_torsion_compliance(data.gear)]),
                                         ("member",), "m N-1",
                                         "line-of-action compliance of the disc twist, pinion and gear"),
            "pem_mesh_stiffness_coupled": v(pem_coupled, ("roll",), "N m-1",
                                            "potential energy mesh stiffness with the whole-gear plane-"
                                            "FE neighbour-tooth coupling (diagnostic, no limit)"),
            "pem_mean_mesh_stiffness_coupled": v(coupled_mean, (), "N m-1",
                                                 "mean of pem_mesh_stiffness_coupled"),
            "pem_mean_mesh_stiffness_coupled_by_plane": v(
                np.array([float(cpl["k_by_plane"][p].mean()) for p in ("stress", "strain")]),
                ("plane_state",), "N m-1", "mean coupled potential energy mesh stiffness with the "
                "plane-stress and the plane-strain cross compliance"),
            "mesh_difference_pem_coupled": v(relative_difference(fe_mean, coupled_mean), (), "1",
                                             "mean FE mesh stiffness / mean coupled potential energy "
                                             "mesh stiffness - 1 (diagnostic, no limit)"),
            "pem_coupled_vs_classical": v(relative_difference(coupled_mean, pem_mean), (), "1",
                                          "mean coupled / mean classical potential energy mesh "
                                          "stiffness - 1"),
            "pem_double_contact_coupling": v(pem_double_coupling, (), "1",
                                             "mean coupled / mean classical potential energy mesh "
                                             "stiffness - 1 where the contact ratio gives two pairs"),
            "plane_fe_mid_flank_radius": v(cpl["mid_radius"], ("member",), "m",
                                           "mid-flank radius (middle of the active profile)"),
            "plane_fe_mid_flank_cross_compliance": v(
                cpl["mid_values"], ("member", "plane_state", "coupling_offset"), "m2 N-1",
                "whole-gear plane FE: line-of-action displacement of the neighbour tooth's flank at "
                "mid-flank per unit line load at mid-flank of tooth 0 (positive away from its mate)"),
            "plane_fe_convergence": v(cpl["convergence"], ("member", "plane_refinement"), "1",
                                      "mid-flank c_+1 on the refined plane mesh / base mesh - 1 "
                                      "(nan when not computed)"),
            "plane_fe_dof": v(cpl["dof"].astype(np.int32), ("member",), "1",
                              "degrees of freedom of the whole-gear plane FE model"),
            "plane_fe_wall_time": v(float(cpl["wall_time"]), (), "s",
                                    "wall time of the plane FE models and the coupled PEM"),
            "fe_independent_pairs_mean": v(indep_mean, (), "N m-1",
                                           "mean of fe_independent_pairs_stiffness"),
            "mesh_difference_pem_independent_pairs": v(d_indep, (), "1", "mean FE sum of single-pair "
                                                       "stiffnesses / mean potential energy mesh - 1"),
            "double_contact_coupling": v(coupling, (), "1", "mean FE mesh stiffness / mean FE sum of "
                                         "single-pair stiffnesses - 1, where the contact ratio and "
                                         "the FE both give two loaded pairs"),
            "pair_difference_pem": v(d_pair, (), "1", "mean FE single-pair stiffness / potential "
                                     "energy single pair - 1, same points on the path"),
            "fe_mesh_by_count": v(by_count(tvms, n_th), ("pairs_in_contact",), "N m-1",
                                  "mean FE mesh stiffness where the contact ratio gives 1 or 2 pairs"),
            "pem_mesh_by_count": v(by_count(pem_mesh, n_th), ("pairs_in_contact",), "N m-1",
                                   "mean potential energy mesh stiffness where the contact ratio "
                                   "gives 1 or 2 pairs"),
            "fe_independent_pairs_by_count": v(by_count(fe_indep, n_th), ("pairs_in_contact",), "N m-1",
                                               "mean fe_independent_pairs_stiffness where the contact "
                                               "ratio gives 1 or 2 pairs"),
            "ky_correlation": v(corr, (), "1", "correlation of FE and Kuang & Yang single-pair stiffness"),
            "ky_mean_difference": v(d_ky, (), "1", "mean FE single-pair stiffness / Kuang & Yang - 1"),
            "alternation_error_in": v(float(errs["in"].max()), (), "1",
                                      "error of the pair-entry boundary / mesh period"),
            "alternation_error_out": v(float(errs["out"].max()), (), "1",
                                       "error of the pair-exit boundary / mesh period"),
            "alternation_error": v(alt_err, (), "1", "largest alternation boundary error / mesh period"),
            "alternation_error_by_load": v(alt_by_load, ("load",), "1",
                                           "largest alternation boundary error / mesh period, per load"),
            "alternation_torque": v(float(loads[il_alt]), (), "N m",
                                    "gear torque of the alternation check"),
            "alternation_resolution": v(resolution, (), "1",
                                        "roll step / mesh period (bound of the boundary location "
                                        "error where a load share jumps between two samples)"),
            "convergence_difference": v(conv, (), "1", "mean TVMS refined FE mesh / base FE mesh - 1"),
            "contact_ratio_theory": v(data.contact_ratio, (), "1", "transverse contact ratio (reference)"),
            "contact_ratio_fe": v(float(mesh["contact_ratio"].values[il]), (), "1",
                                  "loaded contact ratio of the FE-LTCA"),
            "torque": v(torque, (), "N m", "gear torque of the compared load"),
            "passed_mesh_pem": flag(abs(d_pem) <= lim["mesh_relative_difference"]),
            "passed_mesh_iso": flag(abs(d_iso) <= lim["mesh_relative_difference"]),
            "passed_ky_correlation": flag(np.isfinite(corr) and corr >= lim["ky_correlation"]),
            "passed_ky_mean": flag(np.isfinite(d_ky) and abs(d_ky) <= lim["ky_mean_difference"]),
            "passed_alternation": flag(alt_err <= lim["alternation_error"]),
            "passed_convergence": flag(abs(conv) < lim["convergence"]),
        },
        coords={"roll": v(roll, ("roll",), "rad", "pinion roll angle (as in the meshing artefact)"),
                "pair": v(np.arange(fe_pair.shape[1], dtype=np.int32), ("pair",), "1", "tracked pair"),
                "load": v(loads, ("load",), "N m", "gear (output) torque of the meshing artefact"),
                "member": v(np.array(["pinion", "gear"]), ("member",), "1", "gear pair member"),
                "pairs_in_contact": v(counts.astype(np.int32), ("pairs_in_contact",), "1",
                                      "number of pairs in contact from the contact ratio"),
                "plane_state": v(np.array(["stress", "strain"]), ("plane_state",), "1",
                                 "plane state of the whole-gear plane FE"),
                "coupling_offset": v(cpl["offsets"].astype(np.int32), ("coupling_offset",), "1",
                                     "tooth offset of the responding tooth from the loaded tooth 0 "
                                     "(tooth o = tooth 0 turned by 2 pi o / z)"),
                "plane_refinement": v(np.array([1.5, 2.0]), ("plane_refinement",), "1",
                                      "refinement factor of the plane mesh over the base mesh")},
    )
    for tag in ("pinion", "gear"):
        radii = cpl["cross"][(tag, "stress")].radii
        ds = ds.assign_coords({
            f"{tag}_load_radius": v(radii, (f"{tag}_load_radius",), "m",
                                    f"{tag} flank radius of the line load (tooth 0)"),
            f"{tag}_read_radius": v(radii, (f"{tag}_read_radius",), "m",
                                    f"{tag} flank radius of the readout (tooth offset)")})
        ds[f"plane_fe_{tag}_cross_compliance"] = v(
            np.stack([cpl["cross"][(tag, p)].values for p in ("stress", "strain")]),
            ("plane_state", "coupling_offset", f"{tag}_load_radius", f"{tag}_read_radius"), "m2 N-1",
            f"whole-gear plane FE cross compliance of the {tag}: displacement along the line of action "
            "(positive away from the mating flank) of the drive flank of tooth offset at read radius "
            "per unit line load (N/m) along the normal at load radius of tooth 0; divide by the face "
            "width for m/N")
    for name in ("bending", "shear", "axial", "foundation"):
        for tag in ("pinion", "gear"):
            ds[f"pem_{tag}_{name}_stiffness"] = v(1.0 / comp[tag][name], ("path",), "N m-1",
                                                   f"potential energy {name} stiffness of the {tag} tooth")
    ds["pem_hertz_stiffness"] = v(data.k_hertz, (), "N m-1", "Hertzian contact stiffness (Yang & Lin)")
    ds.attrs.update(mesh_period=period, roll_offset=params["roll_offset"],
                    tooth0_roll_offset=offset, xi_start=data.xi_start, xi_end=data.xi_end,
                    base_pitch=data.base_pitch, pinion_base_radius=data.pinion.rb,
                    z_pinion=data.pinion.z, z_gear=data.gear.z, face_width=data.face_width,
                    n_figure_cycles=params["n_figure_cycles"], pair_tooth_source=tooth_source,
                    limits_json=json.dumps(lim, sort_keys=True))
    return ds


ROWS = [
    ("mean FE mesh stiffness", "fe_mean_mesh_stiffness", 1e-6, "MN/m", None),
    ("mean PEM mesh stiffness", "pem_mean_mesh_stiffness", 1e-6, "MN/m", None),
    ("ISO c_gamma_alpha b", "iso_mesh_stiffness", 1e-6, "MN/m", None),
    ("ISO c' b", "iso_single_stiffness", 1e-6, "MN/m", None),
    ("FE vs PEM mesh (rel.)", "mesh_difference_pem", 1.0, "1", "passed_mesh_pem"),
    ("FE vs ISO mesh (rel.)", "mesh_difference_iso", 1.0, "1", "passed_mesh_iso"),
    ("FE sum of single pairs vs PEM (rel.)", "mesh_difference_pem_independent_pairs", 1.0, "1", None),
    ("FE single pair vs PEM on path (rel.)", "pair_difference_pem", 1.0, "1", None),
    ("FE double contact / sum of pairs - 1", "double_contact_coupling", 1.0, "1", None),
    ("FE vs PEM with shared disc twist", "mesh_difference_pem_shared_disc", 1.0, "1", None),
    ("mean PEM with plane-FE coupling", "pem_mean_mesh_stiffness_coupled", 1e-6, "MN/m", None),
    ("FE vs PEM with plane-FE coupling", "mesh_difference_pem_coupled", 1.0, "1", None),
    ("FE vs KY single pair corr.", "ky_correlation", 1.0, "1", "passed_ky_correlation"),
    ("FE vs KY single pair mean (rel.)", "ky_mean_difference", 1.0, "1", "passed_ky_mean"),
    ("alternation error / period", "alternation_error", 1.0, "1", "passed_alternation"),
    ("refined vs base mean TVMS (rel.)", "convergence_difference", 1.0, "1", "passed_convergence"),
]


def table(ds) -> str:
    """The acceptance numbers as a text table."""
    lines = [f"{'quantity':36s} {'value':>12s} unit   status", "-" * 64]
    for label, name, scale, unit, flag in ROWS:
        val = float(ds[name].values) * scale
        status = "" if flag is None else ("pass" if int(ds[flag].values) else "MISS")
        lines.append(f"{label:36s} {val:12.4f} {unit:6s} {status}")
    return "\n".join(lines)


def run(args):
    from ..geometry.spur import load_pair
    from ..io import read_artefact, recorded_inputs, require_made_from, write_artefact
    from ..meshing import KIND as MESHING_KIND
    from ..meshing import validate_meshing
    from ._common import stage_params

    params = stage_params(args, "spur_verify")
    geo = read_artefact(args.geometry, kind="spur-geometry")
    mesh = validate_meshing(read_artefact(args.meshing, kind=MESHING_KIND), args.meshing)
    refined = validate_meshing(read_artefact(args.meshing_refined, kind=MESHING_KIND), args.meshing_refined)
    for ds, path in ((mesh, args.meshing), (refined, args.meshing_refined)):
        require_made_from(ds, path, args.geometry, "geometry artefact")
    made_from = [recorded_inputs(d) for d in (mesh, refined)]
    if made_from[0] and made_from[0] == made_from[1]:  # (artefacts recording no inputs pass)
        raise ArtefactError(f"{args.meshing} and {args.meshing_refined} were computed from the same inputs "
                            "(the same FE compliance): the refined LTCA must use the refined compliance")
    pair = load_pair(geo)
    ds = verify(pair, mesh, refined, params)
    print(table(ds), file=sys.stderr, flush=True)
    write_artefact(ds, args.out, title="spur mesh stiffness verification", stage="spur-verify",
                   config_section=params, inputs=[args.geometry, args.meshing, args.meshing_refined],
                   references=REFERENCES, kind=KIND)
