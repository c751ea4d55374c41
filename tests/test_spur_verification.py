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
    # the second FE level is a coarser one here (half the elements, 22 s instead of ~4 min for the
    # 1.5x refined mesh): the refinement study itself is checked by the study DAG
    coarse, meshing_coarse = work / "compliance_coarse.nc", work / "meshing_coarse.nc"
    steps = [
        ["spur-geometry", "--params", json.dumps(spur["geometry"]), "--case", CASE, "--out", str(geometry)],
        ["spur-compliance", "--params", json.dumps(spur["fe"]), "--geometry", str(geometry),
         "--out", str(compliance)],
        ["spur-compliance", "--params", json.dumps(spur["fe"]), "--geometry", str(geometry),
         "--refinement", "0.5", "--out", str(coarse)],
        ["spur-ltca", "--params", json.dumps(ltca), "--geometry", str(geometry), "--compliance",
         str(compliance), "--out", str(meshing)],
        ["spur-ltca", "--params", json.dumps(ltca), "--geometry", str(geometry), "--compliance",
         str(coarse), "--out", str(meshing_coarse)],
        ["spur-verify", "--params", json.dumps(verify), "--geometry", str(geometry), "--meshing",
         str(meshing), "--meshing-refined", str(meshing_coarse), "--out", str(work / "verification.nc")],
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
    "FE-LTCA mean mesh stiffness is ~16.8 % below the potential-energy method. Verified cause: "
    "the FE bodies couple adjacent loaded teeth (a load on one tooth deflects its neighbour), which "
    "lowers the double-contact stiffness by ~20 % below the sum of the single pairs; the classical "
    "PEM adds independent pairs. Per pair FE and PEM agree within 5 %, the FE sum of single pairs "
    "is within 3 % of the PEM mesh stiffness, and the PEM with the neighbour coupling of an "
    "independent whole-gear plane FE is 2.1 % from the FE (docs/verification_spur.md)"))
def test_mean_mesh_stiffness_against_potential_energy(verification):
    assert abs(float(verification["mesh_difference_pem"])) <= 0.15


def test_potential_energy_miss_stays_the_documented_one(verification):
    """The strict xfail above passes for any miss beyond 15 %; this pins it to the documented
    coupling miss (−16.8 %), so that a gross error of the FE or of the PEM is not an expected
    failure."""
    assert -0.20 < float(verification["mesh_difference_pem"]) < -0.15


def test_superposed_fe_single_pairs_against_potential_energy(verification):
    """The PEM's own construction (independent pairs added) applied to the FE single pairs: per
    pair −4.2 %, added +2.9 %; the double-contact coupling −20.4 % (docs/verification_spur.md)."""
    assert abs(float(verification["pair_difference_pem"])) <= 0.06
    assert abs(float(verification["mesh_difference_pem_independent_pairs"])) <= 0.05
    assert -0.25 < float(verification["double_contact_coupling"]) < -0.15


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



def test_coupled_pem_reproduces_the_fe_coupling(verification):
    """Independent check of the coupling (docs/verification_spur.md): the classical PEM with the
    whole-gear plane-FE neighbour responses of both members between the loaded pairs comes close
    to the FE-LTCA mean and reproduces its double-contact reduction; single contact is unchanged."""
    v = verification
    coupled = v["pem_mesh_stiffness_coupled"]
    assert coupled.attrs["units"] == "N m-1"
    assert v["plane_fe_pinion_cross_compliance"].attrs["units"] == "m2 N-1"
    assert np.all(np.isfinite(coupled.values)) and np.all(coupled.values > 0)
    k_c = float(v["pem_mean_mesh_stiffness_coupled"])
    assert k_c < float(v["pem_mean_mesh_stiffness_shared_disc"]) < float(v["pem_mean_mesh_stiffness"])
    assert abs(float(v["mesh_difference_pem_coupled"])) <= 0.03  # measured −2.1 %
    assert float(v["pem_double_contact_coupling"]) == pytest.approx(float(v["double_contact_coupling"]),
                                                                    abs=0.03)
    one = v["theory_pairs_in_contact"].values == 1
    assert np.allclose(coupled.values[one], v["pem_mesh_stiffness"].values[one], rtol=1e-12)
    by_plane = v["pem_mean_mesh_stiffness_coupled_by_plane"].values
    assert abs(by_plane[1] / by_plane[0] - 1) < 0.01
    conv = v["plane_fe_convergence"].values
    assert np.all(np.isfinite(conv)) and np.all(np.abs(conv) < 1e-3)


def test_plane_fe_neighbour_response_matches_the_3d_fe(chain, verification):
    """The 3-D FE's adjacent-tooth blocks (whole-gear corrected sector) for a uniform line load
    across the face, read as the face average, against the whole-gear plane FE at the mid-flank
    grid row: within 3 % of plane stress for both neighbours of both members."""
    from scipy.interpolate import RectBivariateSpline

    from hypoidlab.contact.fe import BulkCompliance

    work = chain["work"]
    geo, comp = read_artefact(work / "geometry.nc"), read_artefact(work / "compliance.nc")
    mid = verification["plane_fe_mid_flank_radius"].values
    for im, tag in enumerate(("pinion", "gear")):
        bc = BulkCompliance.from_dataset(comp, prefix=f"{tag}_")
        nu, nv = bc.grid_shape
        pos = geo[f"{tag}_position"].values
        radius = np.hypot(pos[:, 0, 0], pos[:, 0, 1])
        row = int(np.argmin(np.abs(radius - mid[im])))
        z = pos[0, :, 2]
        w = np.zeros(nv)
        w[:-1] += 0.5 * np.diff(z)
        w[1:] += 0.5 * np.diff(z)  # trapezoid weights: a uniform line load of 1 N/m
        table = verification[f"plane_fe_{tag}_cross_compliance"]
        radii = table[f"{tag}_load_radius"].values
        for o in (-1, 1):
            blk = bc.block(o).reshape(nu, nv, nu, nv)[row, :, row, :]
            c3 = float(w @ blk @ w) / (z[-1] - z[0])
            c2 = RectBivariateSpline(radii, radii, table.sel(plane_state="stress", coupling_offset=o).values)
            c_stress = float(c2.ev(radius[row], radius[row]))
            assert c3 == pytest.approx(c_stress, rel=0.03), (tag, o)


def test_iso_reference_takes_the_low_load_correction(chain, verification):
    """Below 100 N/mm ISO 6336-1 scales c′ (and c_γα) by (F_t/b / 100 N/mm)^0.25: the stage
    passes the line load of the compared load to the reference."""
    work, spur = chain["work"], load_yaml("config/config.yaml")["spur"]
    light = work / "verification_light.nc"
    verify = dict(spur["verify"], torque=1.05)  # the 1 N/mm load of the chain (T2 = w b d2/2)
    assert main(["spur-verify", "--params", json.dumps(verify), "--geometry", str(work / "geometry.nc"),
                 "--meshing", str(work / "meshing.nc"), "--meshing-refined", str(work / "meshing_coarse.nc"),
                 "--out", str(light)]) == 0
    low = read_artefact(light)
    assert float(low["iso_line_load"]) == pytest.approx(1e3, rel=1e-12)
    assert float(verification["iso_line_load"]) == pytest.approx(200e3, rel=1e-12)
    ratio = float(low["iso_mesh_stiffness"]) / float(verification["iso_mesh_stiffness"])
    assert ratio == pytest.approx((1e3 / 100e3) ** 0.25, rel=1e-12)


def test_verification_inputs_are_refused_before_any_work(chain, capsys):
    """One LTCA given as both mesh levels, and a compared torque that is not a stored load (never
    the nearest one instead), stop the stage with a message; nothing is written."""
    work, spur = chain["work"], load_yaml("config/config.yaml")["spur"]
    bad = work / "bad.nc"
    base = ["spur-verify", "--geometry", str(work / "geometry.nc"), "--meshing", str(work / "meshing.nc")]
    capsys.readouterr()
    assert main([*base, "--params", json.dumps(spur["verify"]), "--meshing-refined",
                 str(work / "meshing.nc"), "--out", str(bad)]) == 2
    assert "computed from the same inputs" in capsys.readouterr().err
    assert main([*base, "--params", json.dumps(dict(spur["verify"], torque=200.0)), "--meshing-refined",
                 str(work / "meshing_coarse.nc"), "--out", str(bad)]) == 2
    assert "load 200 N m is not in the artefact" in capsys.readouterr().err
    assert not bad.exists()
