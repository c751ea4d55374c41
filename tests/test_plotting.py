"""Figure functions: the layout they promise (panels, lines, styles), on synthetic artefacts."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import xarray as xr

from hypoidlab.plotting import dynamics as pd


def _sweep(load: float, order: str, k: int, e: int, offset: float) -> xr.Dataset:
    w = np.linspace(0.5, 2.0, 7)
    lle = np.stack([offset + 0.01 * np.sin(w * p) for p in (1, 2, 3)])
    return xr.Dataset({"lle": (("pass", "value"), lle)},
                      coords={"pass": ["up", "down", "fresh"], "value": w},
                      attrs={"load": load, "fourier_order": order, "tvms_order": k, "te_order": e})


def test_lle_figure_one_panel_per_load_lower_orders_wider():
    orders = (("2", 2, 2), ("8", 8, 8), ("selected", 12, 7))
    sweeps = [_sweep(load, o, k, e, 0.001 * i) for load in (2000.0, 500.0)
              for i, (o, k, e) in enumerate(orders)]
    fig = pd.lle_figure(sweeps[::-1])  # the order of the list does not matter
    axes = fig.axes
    assert [ax.get_title(loc="left") for ax in axes] == ["500 N m", "2000 N m"]
    for ax in axes:
        lines = [ln for ln in ax.get_lines() if ln.get_label().startswith("order")]
        assert [ln.get_label().split()[1] for ln in lines] == ["2", "8", "selected"]
        widths = [ln.get_linewidth() for ln in lines]
        assert widths == sorted(widths, reverse=True) and widths[0] > widths[-1]
        # each line is its sweep's up pass
        load = float(ax.get_title(loc="left").split()[0])
        for ln, (o, _, _) in zip(lines, orders):
            ds = next(d for d in sweeps if d.attrs["load"] == load and d.attrs["fourier_order"] == o)
            np.testing.assert_array_equal(ln.get_ydata(), ds["lle"].values[0])
