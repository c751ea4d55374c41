"""Hypoid/spiral-bevel gear blank by ISO 23509:2016 (Method 0 / Method 1, face milling).

Reads a case file (config/cases/*.yaml, validated against config/schema/hypoid_case.schema.yaml),
runs the standard's full calculation chain (pitch cones, spiral angles, depths, face and root
angles, thicknesses, diameters, crown-to-crossing-point distances, undercut limits) and the mass
properties of both members as steel solids of revolution.

  hypoidlab blank CASE.yaml --json              print every quantity keyed by its ISO symbol
                                                (mm, degrees; masses in kg, inertias in kg m2)
  hypoidlab blank CASE.yaml --out blank.nc [--params JSON]
                                                write the netCDF artefact (SI: m, rad, kg)
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import xarray as xr

from ..config import ConfigError, parse_params
from ..geometry.hypoid.blank import QUANTITIES, blank_si, design_blank, load_case, unit_of
from ..geometry.hypoid.solids import BODY_QUANTITIES, MASS_QUANTITIES, body_dimensions, member_mass_properties
from ..io import variable, write_artefact

KIND = "hypoid-blank"
REFERENCES = ("ISO 23509:2016 Bevel and hypoid gear geometry, clauses 6-8, Table 4, Annex C.5; "
              "Annex F samples F.2 and F.3")


def add_arguments(parser):
    parser.add_argument("case", help="hypoid case file (YAML), e.g. config/cases/hypoid_truck.yaml")
    parser.add_argument("--json", action="store_true",
                        help="print every computed quantity as JSON keyed by ISO symbol (mm, degrees)")
    parser.add_argument("--out", help="write the blank artefact (netCDF, SI units) to this path")
    parser.add_argument("--params", default=None,
                        help="JSON text or @FILE with the one key 'case' of config 'hypoid' (recorded as "
                             "provenance; if given, it must name the same file as CASE)")


def compute(case_path: str) -> tuple[dict, dict, dict]:
    """(validated case, ISO blank in mm/deg, mass properties in SI) of a case file."""
    case = load_case(case_path)
    iso = design_blank(case)
    mass = member_mass_properties(iso, case)
    return case, iso, mass


def to_dataset(case: dict, iso: dict, mass: dict) -> xr.Dataset:
    """Every quantity as a scalar variable named by its ISO symbol (SI units)."""
    si = blank_si(iso)
    data = {}
    for key, (kind, name) in QUANTITIES.items():
        _, unit = unit_of(key)
        data[key] = variable(si[key], (), unit, f"{name} ({key})", iso_symbol=key,
                             trade_unit={"mm": "mm", "deg": "degree", "1": "1"}[kind])
    for key, (unit, name) in MASS_QUANTITIES.items():
        data[key] = variable(mass[key], (), unit, name, iso_symbol=key)
    for key, value in body_dimensions(iso, case).items():
        unit, name = BODY_QUANTITIES[key]
        data[key] = variable(value * 1e-3, (), unit, name)
    mat = case.get("material", {})
    data["youngs_modulus"] = variable(float(mat.get("youngs_modulus", 206.0)) * 1e9, (), "Pa",
                                      "Young's modulus of both members")
    data["poisson_ratio"] = variable(float(mat.get("poisson_ratio", 0.3)), (), "1",
                                     "Poisson ratio of both members")
    data["density"] = variable(float(mat.get("density", 7850.0)), (), "kg m-3",
                               "mass density of both members")
    n1 = float(case.get("operation", {}).get("pinion_speed", 1000.0))
    data["pinion_speed"] = variable(n1 * 2 * math.pi / 60, (), "rad s-1", "reference pinion speed")
    data["mesh_frequency"] = variable(iso["z1"] * n1 / 60, (), "Hz",
                                      "mesh frequency at the reference speed, z1 n1/60")
    ds = xr.Dataset(data)
    ds.attrs.update(hand1=iso["hand1"], hand2="right" if iso["hand1"] == "left" else "left",
                    method=int(iso["method"]), case_name=str(case.get("name", "")),
                    axial_positions=("tzm, txo, txi, x_c: along each member's axis from the crossing "
                                     "point towards its back; pitch apex of member i at -tz_i"))
    return ds


def run(args):
    params = parse_params(args.params) if args.params else {}
    unknown = sorted(set(params) - {"case"})
    if unknown:
        raise ConfigError(f"blank --params: unknown keys {unknown} (allowed: 'case', the hypoid case file)")
    if "case" in params and Path(params["case"]).resolve() != Path(args.case).resolve():
        raise ConfigError(f"--params names case '{params['case']}' but CASE is '{args.case}'")
    if not args.json and not args.out:
        raise ConfigError("blank: give --json, --out FILE, or both")
    case, iso, mass = compute(args.case)
    if args.json:
        out = dict(iso)
        out.update(mass)
        # undefined quantities (rho_lim of a Method 0 pair) print as null
        out = {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in out.items()}
        json.dump(out, sys.stdout, indent=1, sort_keys=True, allow_nan=False)
        sys.stdout.write("\n")
    if args.out:
        ds = to_dataset(case, iso, mass)
        write_artefact(ds, args.out, title=f"ISO 23509 blank of {case.get('name', 'hypoid')}",
                       stage="blank", config_section={"params": params, "case": case},
                       inputs=[args.case], references=REFERENCES, kind=KIND)
