"""The meshing artefact schema, shared by the spur and the hypoid LTCA stages.

Fourier and dynamics stages read only this schema, so they never care which gear pair produced
it. Dimensions: ``load`` (gear/output torque, N m), ``roll`` (one mesh cycle of pinion roll angle,
uniformly spaced, the end point excluded), ``pair`` (tooth pairs tracked, 0 = the pair entering
first), ``xyz`` (components in the fixed frame of the gear pair, docs/conventions.md). The
pinion roll angle of each position is the ``roll`` coordinate and, under the name of the design
contract, the auxiliary coordinate ``roll_angle`` (same values, rad).

Global attributes (all SI): ``z_pinion``, ``z_gear``, ``pinion_axis``/``gear_axis`` (unit vectors),
``pinion_centre``/``gear_centre`` (m), ``reference_pinion_speed`` (rad/s) and
``mesh_frequency`` (Hz) at that speed, ``gear_kind`` ("spur" or "hypoid"), and the rigid-body
properties of both members from their geometry: ``pinion_mass``, ``gear_mass`` (kg),
``pinion_inertia``, ``gear_inertia`` (kg m², about the own axis).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .io import ArtefactError

KIND = "meshing"

#: name -> (dims, units, long_name); every one is required.
VARIABLES: dict[str, tuple[tuple[str, ...], str, str]] = {
    "emf": (("load", "roll"), "N", "equivalent meshing force magnitude"),
    "emf_vector": (("load", "roll", "xyz"), "N", "equivalent meshing force vector (on the gear)"),
    "emp": (("load", "roll", "xyz"), "m", "equivalent meshing point"),
    "loa": (("load", "roll", "xyz"), "1", "line of action unit vector"),
    "lambda_pinion": (("load", "roll"), "m", "directional rotation radius of the pinion"),
    "lambda_gear": (("load", "roll"), "m", "directional rotation radius of the gear"),
    "ute": (("roll",), "rad", "unloaded transmission error of the gear"),
    "lte": (("load", "roll"), "rad", "loaded transmission error of the gear"),
    "ced": (("load", "roll"), "m", "comprehensive elastic deformation along the line of action"),
    "tvms": (("load", "roll"), "N m-1", "time-varying mesh stiffness (secant, emf/ced)"),
    "tvms_tangent": (("load", "roll"), "N m-1", "time-varying mesh stiffness (tangent, d emf/d ced)"),
    "pair_force": (("load", "roll", "pair"), "N", "normal force carried by each tooth pair"),
    "contact_ratio": (("load",), "1", "actual (loaded) contact ratio"),
}

#: optional variables with a fixed meaning when present.
OPTIONAL: dict[str, tuple[tuple[str, ...], str, str]] = {
    "pair_stiffness": (("load", "roll", "pair"), "N m-1", "single-pair mesh stiffness"),
    "load_sharing": (("load", "roll", "pair"), "1", "share of the normal force carried per pair"),
}

COORDS = {
    "load": ("N m", "gear (output) torque"),
    "roll": ("rad", "pinion roll angle within one mesh cycle"),
    "roll_angle": ("rad", "pinion roll angle within one mesh cycle"),
}

ATTRS = ("z_pinion", "z_gear", "pinion_axis", "gear_axis", "pinion_centre", "gear_centre",
         "reference_pinion_speed", "mesh_frequency", "gear_kind", "pinion_mass", "gear_mass",
         "pinion_inertia", "gear_inertia")


def _load_hits(values, load: float) -> np.ndarray:
    """Indices of ``values`` equal to the gear torque ``load`` to 1e-9 (relative and N m)."""
    return np.flatnonzero(np.isclose(np.asarray(values, dtype=float), float(load), rtol=1e-9, atol=1e-9))


def has_load(values, load: float) -> bool:
    """Whether ``load`` is one of the gear torques ``values`` in the sense of :func:`load_index`
    (the workflow's checks of the loads that figures and checks name, before any job)."""
    return _load_hits(values, load).size > 0


def load_index(values, load: float, source: str, hint: str = "") -> int:
    """Index of the gear torque ``load`` (N m) among the artefact's ``load`` values (to 1e-9
    relative); an ArtefactError naming ``source``, the available loads and ``hint`` when it is
    not one of them (never the nearest load instead)."""
    values = np.asarray(values, dtype=float)
    hit = _load_hits(values, load)
    if hit.size == 0:
        raise ArtefactError(f"{source}: load {float(load):.12g} N m is not in the artefact (available: "
                            f"{', '.join(f'{v:.12g}' for v in values)} N m){hint}")
    return int(hit[0])


def load_or_largest(values, load: float | None, source: str, hint: str = "") -> int:
    """:func:`load_index` of ``load``, or the index of the largest stored load when it is None."""
    if load is None:
        values = np.asarray(values, dtype=float)
        if values.size == 0:
            raise ArtefactError(f"{source}: no loads stored")
        return int(np.argmax(values))
    return load_index(values, load, source, hint)


def mesh_period(z_pinion: int) -> float:
    """Pinion roll angle of one mesh cycle, 2π/z1 (rad)."""
    return 2.0 * np.pi / z_pinion


def validate_meshing(ds: xr.Dataset, source: str = "meshing artefact") -> xr.Dataset:
    """Check ``ds`` against the schema; raise :class:`ArtefactError` naming what is wrong.

    Checks: required variables with their dims and units (optional ones too when present),
    attributes, the coordinates' units, loads positive and strictly increasing, the roll coordinate
    uniform and spanning exactly one mesh cycle (end point excluded) and ``roll_angle`` equal to
    it, finite values, a positive mesh stiffness and force.
    """
    problems = []
    for name, (dims, units, _) in {**VARIABLES, **OPTIONAL}.items():
        if name not in ds:
            if name in VARIABLES:
                problems.append(f"missing variable '{name}'")
            continue
        if tuple(ds[name].dims) != dims:
            problems.append(f"'{name}' has dims {tuple(ds[name].dims)}, expected {dims}")
        if ds[name].attrs.get("units") != units:
            problems.append(f"'{name}' has units '{ds[name].attrs.get('units')}', expected '{units}'")
        elif not np.all(np.isfinite(ds[name].values)):
            problems.append(f"'{name}' has non-finite values")
    for name in ATTRS:
        if name not in ds.attrs:
            problems.append(f"missing global attribute '{name}'")
    for name, (units, _) in COORDS.items():
        if name not in ds.coords:
            problems.append(f"missing coordinate '{name}'")
        elif ds[name].attrs.get("units") != units:
            problems.append(f"coordinate '{name}' has units '{ds[name].attrs.get('units')}', "
                            f"expected '{units}'")
    if problems:
        raise ArtefactError(f"{source}: " + "; ".join(problems))
    load = ds["load"].values
    if load.size == 0 or not np.all(np.isfinite(load)) or np.any(load <= 0) or np.any(np.diff(load) <= 0):
        raise ArtefactError(f"{source}: the load coordinate must hold finite gear torques > 0 in strictly "
                            f"increasing order, got {load.tolist()} N m")
    for name in ("tvms", "emf"):
        if np.any(ds[name].values <= 0):
            raise ArtefactError(f"{source}: '{name}' must be > 0 at every load and position "
                                f"(smallest {float(ds[name].min()):.6g} {VARIABLES[name][1]})")
    roll = ds["roll"].values
    if roll.size < 8:
        raise ArtefactError(f"{source}: roll has {roll.size} positions, need >= 8 per mesh cycle")
    step = np.diff(roll)
    if np.any(step <= 0) or np.ptp(step) > 1e-9 * abs(step.mean()) + 1e-15:
        raise ArtefactError(f"{source}: roll positions are not uniformly spaced")
    period = mesh_period(int(ds.attrs["z_pinion"]))
    if abs(step.mean() * roll.size - period) > 1e-9 * period:
        raise ArtefactError(
            f"{source}: roll spans {step.mean() * roll.size:.6g} rad, not one mesh cycle "
            f"2π/z1 = {period:.6g} rad (data must be periodic, end point excluded)"
        )
    if ds["roll_angle"].dims != ("roll",) or not np.array_equal(ds["roll_angle"].values, roll):
        raise ArtefactError(f"{source}: coordinate 'roll_angle' must hold the values of 'roll' on dim 'roll'")
    omega = float(np.asarray(ds.attrs["reference_pinion_speed"]))
    f_mesh = float(np.asarray(ds.attrs["mesh_frequency"]))
    expected = int(ds.attrs["z_pinion"]) * omega / (2 * np.pi)
    if not np.isfinite(f_mesh) or f_mesh <= 0 or abs(f_mesh - expected) > 1e-6 * expected:
        raise ArtefactError(f"{source}: mesh_frequency = {f_mesh} Hz is not z1·ω1/(2π) = "
                            f"{expected} Hz of reference_pinion_speed = {omega} rad/s")
    return ds


def build_meshing(load, roll, data: dict, attrs: dict, extra: dict | None = None) -> xr.Dataset:
    """Assemble a meshing dataset with the schema's dims, units and long names.

    ``data`` maps every name of :data:`VARIABLES` (and optionally of :data:`OPTIONAL`) to an
    array of the schema's dims; ``extra`` maps further names to ``(dims, array, units,
    long_name)``; ``attrs`` holds :data:`ATTRS`. The result is validated before it is returned.
    """
    spec = {**VARIABLES, **OPTIONAL}
    unknown = set(data) - set(spec)
    if unknown:
        raise ArtefactError(f"not meshing-schema variables: {sorted(unknown)} (use 'extra')")
    variables = {name: (spec[name][0], np.asarray(value),
                        {"units": spec[name][1], "long_name": spec[name][2]})
                 for name, value in data.items()}
    for name, (dims, value, units, long_name) in (extra or {}).items():
        variables[name] = (dims, np.asarray(value), {"units": units, "long_name": long_name})
    coords = {
        "load": ("load", np.asarray(load, float),
                 {"units": COORDS["load"][0], "long_name": COORDS["load"][1]}),
        "roll": ("roll", np.asarray(roll, float),
                 {"units": COORDS["roll"][0], "long_name": COORDS["roll"][1]}),
        "roll_angle": ("roll", np.asarray(roll, float),
                       {"units": COORDS["roll_angle"][0], "long_name": COORDS["roll_angle"][1]}),
        "xyz": ("xyz", np.array(["x", "y", "z"]), {"units": "1", "long_name": "Cartesian component"}),
    }
    ds = xr.Dataset(variables, coords=coords, attrs=dict(attrs))
    return validate_meshing(ds, "new meshing dataset")
