"""File names of the study's figures, shared by the workflow (which declares them as outputs) and
the notebooks (which write them). No matplotlib here: the workflow imports this on every run."""

from __future__ import annotations

from collections.abc import Iterable


def dynamics_figure_names(response_omega_h: Iterable[float], omega_orders: Iterable[str]) -> dict[str, str]:
    """Figure key → file stem of the dynamics notebook: responses and pinion X/Y/Z per ω_h of the
    responses, one ω_h bifurcation diagram per Fourier order, and the single figures."""
    names = {}
    for w in response_omega_h:
        tag = f"{float(w):.2f}".replace(".", "p")
        names[f"response_{tag}"] = f"dynamics_response_w{tag}"
        names[f"pinion_{tag}"] = f"dynamics_pinion_xyz_w{tag}"
    for order in omega_orders:
        names[f"bifurcation_{order}"] = f"dynamics_bifurcation_omega_O{order}"
    names["damping"] = "dynamics_bifurcation_damping"
    names["backlash"] = "dynamics_bifurcation_backlash"
    names["spectra"] = "dynamics_spectra"
    names["regime"] = "dynamics_regime_map"
    names["lle"] = "dynamics_lle_omega"
    return names
