"""Local synthesis of the pinion machine settings at the mean contact point.

Litvin's local synthesis (Litvin & Fuentes 2004, §9.5-9.6 and §21.6; Litvin, Wang, Handschuh,
"Computerized generation and simulation of meshing and contact of spiral bevel gears with
improved geometry", Comput. Methods Appl. Mech. Eng. 158 (1998) 35-64; Litvin, Fuentes, Fan,
Handschuh, "Computerized design, simulation of meshing, and contact and stress analysis of
face-milled formate generated spiral bevel gears", Mech. Mach. Theory 37 (2002) 441-459) fixes
the pinion settings from three conditions at the mean point M, besides tangency of the flanks
at M (which the virtual generator of ``machine.conjugate_pinion_generator`` gives exactly):

1. the direction of the contact path on the gear flank (angle η on the gear's projected tooth
   plane, ``tca.path_angle``),
2. the major axis 2a of the instantaneous contact ellipse at the elastic approach δ = 6.32 µm,
3. the level of the parabolic transmission error, its amplitude at the transfer points
   phi1 = +-pi/z1 of the parabola TE = 1/2 TE''(0) phi1^2 (TE''(0): derivative of the gear
   ratio m21'),
4. (added here) a symmetric parabola, TE'''(0) = 0 (third-order modified roll D), so that
   the transfer points of adjacent pairs fall near +-pi/z1.

Litvin solves the three conditions in closed form through the principal curvatures of the
flanks; here the four conditions are solved numerically for four pinion parameters that keep the
tangency at M: the pinion cutter radius mismatch Δr (``machine.mismatch_cutter``, the
blade line through M unchanged), the parabolic blade-profile coefficient a_p (vertex at M) and
the modified-roll coefficients C and D. The local quantities come from the TCA itself at
φ1 = 0, ±Δφ, ±2Δφ (Δφ = 0.15 pitch): η from the path chord, 2a from the gap quadratic form at M,
TE''(0) and TE'''(0) from central differences. A bounded least-squares solve
(scipy.optimize.least_squares, trust-region reflective) drives the residuals to zero; the
ellipse length is a soft target. :func:`synthesize_pinion_global` then rescales the local TE-level
target by target / (peak-to-peak TE of the multi-pair TCA) so that the full TCA meets the
amplitude (the TE of a z1 = 10 pinion is not exactly parabolic over ±π/z1).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import least_squares

from ...config import ConfigError
from .generation import GenerationError, Generator
from .machine import PairGeometry, mismatch_cutter
from .surfaces import PINION_TOP_FRACTION
from .tca import TCA, projected_coordinates

#: weight of the ellipse-length residual: a soft target (the path direction, the TE level and
#: the symmetry of the TE parabola are hard conditions; the ellipse is made as close to its target
#: as they allow, and the achieved length is reported)
ELLIPSE_WEIGHT = 0.05

#: where the synthesis targets come from, named in its messages (see :func:`design_settings`)
TARGET_KEYS = "synthesis targets (case design_targets, else machine_settings.pinion.targets)"


@dataclass(frozen=True)
class SynthesisTargets:
    """Design targets at the mean point: path angle η (rad, see ``tca.path_angle``), major axis
    of the contact ellipse 2a (m) at the elastic approach ``tca.ELASTIC_APPROACH`` (6.32 µm),
    TE amplitude at the transfer points (rad)."""

    path_angle: float
    ellipse_length: float
    te_amplitude: float


def local_quantities(pair: PairGeometry, side: str, pin_gen: Generator, gear_gen: Generator,
                     dphi_fraction: float = 0.15, warm: dict | None = None) -> dict:
    """η (rad), 2a (m), TE''(0), TE'''(0), the parabolic amplitude at ±π/z1 (rad) and the
    cubic-to-quadratic ratio at ±π/z1 (asymmetry), all at the mean point. ``warm``: a dict
    holding the tangency solutions of the previous (nearby) design as Newton start values; it
    is updated with the new ones."""
    tca = TCA(pair, side, pin_gen, gear_gen)
    X0 = tca.solve(np.array(0.0), tca.mean_guess())
    dphi = dphi_fraction * 2 * np.pi / pair.pinion.z
    Xp, Xm, Xpp, Xmm = tca.star(X0, dphi, None if warm is None else warm.get("X"))
    if warm is not None:
        warm["X"] = np.stack([Xp, Xm, Xpp, Xmm])
    phis = np.array([-2 * dphi, -dphi, 0.0, dphi, 2 * dphi])
    res = tca._result(phis, np.stack([Xmm, Xm, X0, Xp, Xpp]))
    te = res.te
    te2 = (te[1] + te[3] - 2 * te[2]) / dphi**2
    te3 = (te[4] - 2 * te[3] + 2 * te[1] - te[0]) / (2 * dphi**3)
    Lh = projected_coordinates(pair.gear, res.r_gear_body)
    d = Lh[3] - Lh[1]
    if d[1] < 0:
        d = -d
    eta = float(np.arctan2(d[1], d[0]))
    a, _, _, lam = tca.ellipse(res, 2)
    half = np.pi / pair.pinion.z
    amp = -0.5 * te2 * half**2
    asym = te3 * half / (3.0 * te2) if te2 != 0 else np.inf
    return {"path_angle": eta, "ellipse_length": 2 * a, "te2": te2, "te3": te3, "te_amplitude": amp,
            "te_asymmetry": asym, "lambda": lam}


def synthesize_pinion(pair: PairGeometry, side: str, conj_gen: Generator, gear_gen: Generator,
                      targets: SynthesisTargets, x0=None, tol: float = 1e-4):
    """Pinion generator meeting ``targets``; returns (generator, report dict).

    Unknowns x = (Δr/r_c0, a_p (1/m), C, D); the fourth condition makes the TE parabola
    symmetric (TE'''(0) = 0, as the cubic-to-quadratic ratio at ±π/z1). The default
    start x0 = (−0.02σ, −0.25, −0.005σ, 0.005), with σ the gear blade (−1 inside blade, convex
    drive flank; +1 outside blade, concave coast flank): a larger pinion cutter radius on the
    drive flank, a smaller one on the coast flank, a slightly crowned blade and roll corrections
    of the order an 8 arcsec parabola of a z1 = 10 pinion needs (the truck case converges from it
    in 8-9 residual evaluations per flank, from the former start (−0.05σ, −0.5 or 0, 0.02σ, 0)
    in 14-18).
    ``tol``: largest accepted scaled residual of the hard conditions (path angle per 5°, relative
    amplitude, asymmetry); the ellipse length is a soft target (:data:`ELLIPSE_WEIGHT`)."""
    rc0 = pair.r_c0
    if x0 is None:
        sg = gear_gen.blade.sigma
        x0 = (-0.02 * sg, -0.25, -0.005 * sg, 0.005)

    def build(x):
        g = mismatch_cutter(conj_gen, x[0] * rc0, a_p=x[1])
        return replace(g, roll_C=x[2], roll_D=x[3])

    warm = {}

    def resid(x):
        try:
            q = local_quantities(pair, side, build(x), gear_gen, warm=warm)
        except (GenerationError, np.linalg.LinAlgError):
            return np.array([10.0, 10.0, 10.0, 10.0])
        if not np.isfinite(q["ellipse_length"]):
            el = 10.0
        else:
            el = (q["ellipse_length"] - targets.ellipse_length) / targets.ellipse_length
        dth = np.angle(np.exp(2j * (q["path_angle"] - targets.path_angle))) / 2
        return np.array([dth / np.radians(5.0), ELLIPSE_WEIGHT * el,
                         (q["te_amplitude"] - targets.te_amplitude) / targets.te_amplitude,
                         q["te_asymmetry"]])

    sol = least_squares(resid, np.asarray(x0, float), method="trf", diff_step=1e-4, xtol=1e-6,
                        ftol=1e-6, gtol=1e-8, max_nfev=60,
                        bounds=([-0.5, -200.0, -2.0, -20.0], [0.5, 200.0, 2.0, 20.0]))
    gen = build(sol.x)
    q = local_quantities(pair, side, gen, gear_gen)
    hard = np.abs(sol.fun[[0, 2, 3]])
    if np.max(hard) > tol:
        raise ConfigError(
            f"{TARGET_KEYS} ({side}): local synthesis did not reach the targets "
            f"(residuals {np.round(sol.fun, 4).tolist()}); path angle {np.degrees(q['path_angle']):.2f} "
            f"deg, ellipse {q['ellipse_length'] * 1e3:.2f} mm, TE amplitude "
            f"{q['te_amplitude'] * 206264.8:.2f} arcsec")
    report = {"d_radius": sol.x[0] * rc0, "a_p": sol.x[1], "roll_C": sol.x[2], "roll_D": sol.x[3],
              "nfev": sol.nfev,
              "x": sol.x, **{k: v for k, v in q.items() if k != "lambda"}}
    return gen, report


def envelope_amplitude(pair: PairGeometry, side: str, pin_gen: Generator, gear_gen: Generator,
                       points_per_pitch: int = 12, range_pitches: float = 1.2,
                       pinion_top: float = PINION_TOP_FRACTION, root_margin: float = 0.03) -> float:
    """Peak-to-peak TE (rad) of the multi-pair TCA envelope over two mesh cycles (flanks bounded
    as the surface grids, :func:`~hypoidlab.geometry.hypoid.surfaces.working_bounds`: the gear
    from ``root_margin`` of its depth, the pinion up to ``pinion_top`` of its depth)."""
    from .surfaces import working_bounds
    from .tca import te_envelope

    bounds = working_bounds(pair, gear_gen, pin_gen, root_margin=root_margin, pinion_top=pinion_top)
    tca = TCA(pair, side, pin_gen, gear_gen, bounds=bounds)
    pitch = 2 * np.pi / pair.pinion.z
    n_half = max(2, round(points_per_pitch * range_pitches))
    res = tca.run(range_pitches * pitch, n_half)
    phi = np.linspace(-pitch, pitch, 129)
    te = te_envelope(res.phi1, res.te, pair.pinion.z, phi)
    if not np.all(np.isfinite(te)):
        raise GenerationError(f"{side}: the contact of one tooth pair does not span a mesh cycle "
                              "(contact ratio below 1 within the flank boundaries)")
    return float(te.max() - te.min())


def synthesize_pinion_global(pair: PairGeometry, side: str, conj_gen: Generator, gear_gen: Generator,
                             targets: SynthesisTargets, iterations: int = 2,
                             pinion_top: float = PINION_TOP_FRACTION, root_margin: float = 0.03):
    """Local synthesis whose TE-level target is corrected so that the amplitude of the full TCA
    envelope (adjacent pairs, transfer points where the parabolas intersect, not at ±π/z1 when
    TE is asymmetric) meets ``targets.te_amplitude``: the local amplitude target is rescaled by
    target/achieved (secant on a nearly proportional relation) up to ``iterations`` times, until
    the envelope is within 2 % of the target (a warning if it is not then)."""
    local = targets
    gen, rep = synthesize_pinion(pair, side, conj_gen, gear_gen, local)
    amp = envelope_amplitude(pair, side, gen, gear_gen, pinion_top=pinion_top, root_margin=root_margin)
    for _ in range(iterations):
        if abs(amp - targets.te_amplitude) < 0.02 * targets.te_amplitude:
            break
        local = replace(local, te_amplitude=local.te_amplitude * targets.te_amplitude / amp)
        gen, rep = synthesize_pinion(pair, side, conj_gen, gear_gen, local, x0=rep["x"])
        amp = envelope_amplitude(pair, side, gen, gear_gen, pinion_top=pinion_top, root_margin=root_margin)
    if iterations > 0 and abs(amp - targets.te_amplitude) >= 0.02 * targets.te_amplitude:
        warnings.warn(f"{TARGET_KEYS} ({side}): the TE envelope amplitude "
                      f"{amp * 206264.8:.3f} arcsec is not within 2 % of the target "
                      f"{targets.te_amplitude * 206264.8:.3f} arcsec after {iterations} corrections",
                      RuntimeWarning, stacklevel=2)
    rep["envelope_amplitude"] = amp
    rep["local_te_target"] = local.te_amplitude
    return gen, rep


GENERATORS = ("gear", "pinion", "pinion_conjugate")


def _explicit_generator(d: dict) -> Generator:
    """Generator of a case-file summary (mm / deg, schema hypoid_settings)."""
    from .machine import MachineSummary, generator_from_summary

    mm, deg = 1e-3, np.pi / 180
    s = MachineSummary(
        radial_setting=d["radial_setting"] * mm, cradle_angle=d["cradle_angle"] * deg,
        tilt=d.get("tilt", 0.0) * deg, swivel=d.get("swivel", 0.0) * deg,
        machine_root_angle=d["machine_root_angle"] * deg, blank_offset=d["blank_offset"] * mm,
        sliding_base=d["sliding_base"] * mm, machine_centre_to_back=d["machine_centre_to_back"] * mm,
        ratio_of_roll=d["ratio_of_roll"], roll_C=d.get("roll_C", 0.0), roll_D=d.get("roll_D", 0.0),
        roll_centre=d.get("roll_centre", 0.0) * deg,
        phase=d.get("phase", 0.0) * deg, normal_sign=d.get("normal_sign", 1), sigma=d["sigma"],
        point_radius=d["point_radius"] * mm, blade_angle=d["blade_angle"] * deg,
        edge_radius=d.get("edge_radius", 0.0) * mm, profile_parabola=d.get("profile_parabola", 0.0),
        profile_vertex=d.get("profile_vertex", 0.0) * mm, blade_phase=d.get("blade_phase", 0.0) * deg)
    g = generator_from_summary(s)
    return replace(g, meta={"s_P": d.get("s_mean", 0.0) * mm, "theta_P": d.get("theta_mean", 0.0) * deg})


def design_settings(pair: PairGeometry, settings: dict, design_targets: dict | None = None,
                    iterations: int = 3, pinion_top: float = PINION_TOP_FRACTION,
                    root_margin: float = 0.03) -> dict:
    """Generators of both flanks: {side: {"gear", "pinion", "pinion_conjugate": Generator,
    "report": dict}} from the validated ``machine_settings`` mapping (schema hypoid_settings).

    Synthesis targets: ``machine_settings.pinion.targets``; the case's ``design_targets``
    (``te_amplitude`` in arcsec, ``ellipse_length_fraction`` a value or a [low, high] range whose
    middle is used, ``path_angle`` in deg, one value or a mapping per side) take precedence where
    given. ``design_targets.mean_contact_point`` {face, profile} (fractions of the gear flank,
    :func:`machine.mean_point_target`) places the mean point M of the synthesised flanks
    (:func:`machine.mean_contact_point`; without it M is the calculation point P). Sides not
    listed in ``synthesize_sides`` get the exact conjugate pinion flank (line contact, zero
    transmission error). ``iterations``: TE-level corrections of :func:`synthesize_pinion_global`;
    ``pinion_top``, ``root_margin``: the flank bounds of its TCA envelope, those the surfaces stage
    grids (config ``hypoid.geometry``)."""
    from .machine import (
        SIDES,
        conjugate_pinion_generator,
        flank_fractions,
        formate_gear_generator,
        mean_contact_point,
    )

    out = {}
    pin = settings.get("pinion", {})
    method = pin.get("method", "synthesis")
    edge = settings.get("gear", {}).get("edge_radius", 0.3) * 1e-3
    t = dict(pin.get("targets", {}))
    dt = design_targets or {}
    if "te_amplitude" in dt:
        t["te_amplitude"] = float(dt["te_amplitude"])
    if "ellipse_length_fraction" in dt:
        v = dt["ellipse_length_fraction"]
        t["ellipse_length_fraction"] = float(np.mean(v)) if isinstance(v, list | tuple) else float(v)
    path = {s: t.get("path_angle", 30.0) for s in SIDES}
    if "path_angle" in dt:
        v = dt["path_angle"]
        path.update({s: v for s in SIDES} if not isinstance(v, dict) else v)
    for s, v in path.items():
        if s not in SIDES or not isinstance(v, int | float) or not 5.0 <= v <= 175.0:
            raise ConfigError(f"design_targets.path_angle: {s} = {v!r}; give a number in [5, 175] deg "
                              "or a mapping {drive: deg, coast: deg}")
    for side in SIDES:
        gear = formate_gear_generator(pair, side, edge_radius=edge)
        conj = conjugate_pinion_generator(pair, gear, side)
        report = {"method": method}
        if method == "conjugate" or (method == "synthesis"
                                      and side not in pin.get("synthesize_sides", ["drive"])):
            pg = conj
            report["method"] = "conjugate"
        elif method == "explicit":
            if "explicit" not in pin:
                raise ConfigError("machine_settings.pinion.explicit is required with method 'explicit'")
            pg = _explicit_generator(pin["explicit"][side])
        else:
            b2 = pair.gear.b_toe + pair.gear.b_heel
            if "mean_contact_point" in dt:
                prof = float(dt["mean_contact_point"].get("profile", 0.5))
                face = float(dt["mean_contact_point"].get("face", 0.5))
                mcp = mean_contact_point(pair, gear, conj, prof, face)
                meta = {k: mcp[k] for k in ("s_P", "theta_P", "zeta_P")}
                gear = replace(gear, meta=dict(gear.meta, **meta, phi_mean=mcp["phi2"]))
                conj = replace(conj, roll_centre=mcp["psi_P"],
                               meta=dict(conj.meta, **meta, psi_P=mcp["psi_P"], phi_mean=mcp["phi1"]))
                ff, pf = flank_fractions(pair, mcp["L"], mcp["h"])
                report.update(mean_L=mcp["L"], mean_h=mcp["h"], mean_face_fraction=float(ff),
                              mean_profile_fraction=float(pf), mean_psi=mcp["psi_P"],
                              mean_phi1=mcp["phi1"], mean_phi2=mcp["phi2"])
            targets = SynthesisTargets(path_angle=np.radians(path[side]),
                                       ellipse_length=t.get("ellipse_length_fraction", 0.2) * b2,
                                       te_amplitude=t.get("te_amplitude", 8.0) / 206264.806)
            pg, rep = synthesize_pinion_global(pair, side, conj, gear, targets, iterations=iterations,
                                               pinion_top=pinion_top, root_margin=root_margin)
            report.update({k: v for k, v in rep.items() if k != "x"})
            report.update(target_path_angle=targets.path_angle,
                          target_ellipse_length=targets.ellipse_length,
                          target_te_amplitude=targets.te_amplitude)
        out[side] = {"gear": gear, "pinion": pg, "pinion_conjugate": conj, "report": report}
    return out
