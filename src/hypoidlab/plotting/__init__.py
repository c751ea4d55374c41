"""Figure functions used by the papermill notebooks (the notebooks compute nothing themselves).

:mod:`hypoidlab.plotting.style` holds the shared paper style, :func:`save_figure` and
:func:`notebook_path`; :mod:`hypoidlab.plotting.names` the figure and dynamics artefact file
names the workflow declares; one module per figure group (``spur``, ...) builds the figures from
artefact datasets.
The style names are imported on first use, so that :mod:`~hypoidlab.plotting.names` can be read
without loading matplotlib (the workflow reads it on every run).
"""

from importlib import import_module

__all__ = ["FIGURE_FORMATS", "apply_style", "notebook_path", "paper_style", "save_figure"]


def __getattr__(name: str):
    if name in __all__:
        return getattr(import_module(".style", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
