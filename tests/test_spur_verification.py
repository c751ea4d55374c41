"""The spur FE-LTCA → mesh-stiffness principle against independent references (issue acceptance).

Runs the real chain (geometry → 3-D FE compliance → LTCA → verification) through the CLI with
the study's own spur settings (config/config.yaml), at the light alternation load and the
verification load of 200 N/mm. The 1.5× mesh-refinement study is part of the study DAG
(results/spur/verification.nc, `convergence_difference`), not of this test: it needs a
140k-DOF model per member. The diagnosis of the potential-energy miss (tooth-to-tooth coupling
through the bodies, docs/verification_spur.md) is checked on the same chain.
"""

import json

import numpy as np
import pytest

from hypoidlab.cli import main
from hypoidlab.config import load_yaml
from hypoidlab.io import read_artefact

CASE = "config/cases/spur_verification.yaml"


@pytest.fixture(scope="module")
def chain(tmp_path_factory):
    work = tmp_path_factory.mktemp("spur")
    spur = load_yaml("config/config.yaml")["spur"]
    ltca = dict(spur["ltca"], loads=[1.0, 200.0])
    verify = dict(spur["verify"], torque=210.0)
    geometry, compliance, meshing = work / "geometry.nc", work / "compliance.nc", work / "meshing.nc"
    steps = [
        ["spur-geometry", "--params", json.dumps(spur["geometry"]), "--case", CASE, "--out", str(geometry)],
        ["spur-compliance", "--params", json.dumps(spur["fe"]), "--geometry", str(geometry),
         "--out", str(compliance)],
        ["spur-ltca", "--params", json.dumps(ltca), "--geometry", str(geometry), "--compliance",
         str(compliance), "--out", str(meshing)],
        # the refined-mesh input is the base mesh here: convergence is checked by the study DAG
        ["spur-verify", "--params", json.dumps(verify), "--geometry", str(geometry), "--meshing",
         str(meshing), "--meshing-refined", str(meshing), "--out", str(work / "verification.nc")],
    ]
    for argv in steps:
        assert main(argv) == 0, argv[0]
    return {"work": work, "ltca": ltca, "verification": read_artefact(work / "verification.nc")}


@pytest.fixture(scope="module")
def verification(chain):
    return chain["verification"]


def test_mean_mesh_stiffness_against_iso(verification):
    assert abs(float(verification["mesh_difference_iso"])) <= 0.15


@pytest.mark.xfail(strict=True, reason=(
    "FE-LTCA mean mesh stiffness is ~15.4 % below the potential-energy method. Verified cause: "
    "the FE bodies couple adjacent loaded teeth (a load on one tooth deflects its neighbour), which "
    "lowers the double-contact stiffness by ~20 % below the sum of the single pairs; the classical "
    "PEM adds independent pairs. Per pair FE and PEM agree within 3 %, the FE sum of single pairs "
    "is within 5 % of the PEM mesh stiffness (docs/verification_spur.md)"))
def test_mean_mesh_stiffness_against_potential_energy(verification):
    assert abs(float(verification["mesh_difference_pem"])) <= 0.15


def test_superposed_fe_single_pairs_against_potential_energy(verification):
    """The PEM's own construction (independent pairs added) applied to the FE single pairs."""
    assert abs(float(verification["pair_difference_pem"])) <= 0.15
    assert abs(float(verification["mesh_difference_pem_independent_pairs"])) <= 0.15
    assert float(verification["double_contact_coupling"]) < -0.10


def test_double_contact_gap_is_tooth_to_tooth_coupling(chain, verification):
    """At the most evenly shared double-contact position, removing the off-diagonal tooth blocks
    of both members' compliance (no load path from one tooth to its neighbour) brings the FE mesh
    stiffness to the sum of the two single-pair stiffnesses; with them it is far below."""
    from hypoidlab.contact.ltca import MemberCompliance
    from hypoidlab.stages.spur_ltca import build_model

    work = chain["work"]
    model, _ = build_model(read_artefact(work / "geometry.nc"), read_artefact(work / "compliance.nc"),
                           chain["ltca"])
    share = verification["fe_load_sharing"].values
    both = ((verification["theory_pairs_in_contact"].values == 2)
            & (verification["fe_pairs_in_contact"].values == 2))
    assert both.any()
    balance = np.where(both, np.sort(share, axis=1)[:, -2], -1.0)  # smaller of the two shares
    j = int(np.argmax(balance))
    torque = float(verification["torque"])
    k_sum = float(verification["fe_independent_pairs_stiffness"].values[j])
    k_mesh = float(verification["fe_mesh_stiffness"].values[j])
    centre = model.find_centre()
    phi = float(verification["roll"].values[j])

    def mesh_stiffness():
        res = model.solve(model.position(phi, centre), torque)
        return float(np.linalg.norm(res.force) / (res.lambda_gear * res.solution.theta))

    assert mesh_stiffness() == pytest.approx(k_mesh, rel=1e-3)
    for name in ("cp", "cg"):
        mc = getattr(model, name)
        blocks = np.where((mc.offsets == 0)[:, None, None], mc.matrix, 0.0)
        object.__setattr__(model, name, MemberCompliance(mc.offsets, blocks, mc.u, mc.v))
    k_uncoupled = mesh_stiffness()
    assert k_uncoupled == pytest.approx(k_sum, rel=0.03)
    assert k_mesh < 0.85 * k_uncoupled
    # the cross compliance c of the two pairs (2×2 compliance [[a, c], [c, b]], 1ᵀC⁻¹1 = k_mesh,
    # a, b the single pairs scaled to the uncoupled sum) is at least the twist of the two discs
    # alone and below either pair's own compliance
    k_pairs = verification["fe_pair_stiffness"].values[j]
    k_pairs = k_pairs[verification["fe_load_sharing"].values[j] > 0.01] * k_uncoupled / k_sum
    a, b = 1.0 / k_pairs
    cross = (1.0 - np.sqrt(1.0 - k_mesh * (a + b) + k_mesh**2 * a * b)) / k_mesh
    twist = float(verification["disc_torsion_compliance"].values.sum())
    assert twist < cross < min(a, b)


def test_single_pair_stiffness_against_kuang_yang(verification):
    assert float(verification["ky_correlation"]) >= 0.95
    assert abs(float(verification["ky_mean_difference"])) <= 0.20


def test_single_double_alternation_at_contact_ratio_boundaries(verification):
    assert float(verification["alternation_torque"]) == pytest.approx(1.05)
    assert float(verification["alternation_error"]) <= 0.02

