"""The parameter grids of the dynamics sweeps and their cut into chunks (numpy only: the workflow
checks every sweep of the config with :func:`check_sweeps` before any job, through
:func:`hypoidlab.dynamics.plan.check_dynamics_config`)."""

from __future__ import annotations

import numpy as np

from ..config import ConfigError


def sweep_values(start: float, stop: float, points: int) -> np.ndarray:
    """Uniformly spaced parameter values (both ends included)."""
    if points < 1:
        raise ConfigError(f"dynamics: sweep points = {points} (allowed: >= 1)")
    if points > 1 and not stop > start:
        raise ConfigError(f"dynamics: sweep range start = {start} must be < stop = {stop}")
    return np.linspace(start, stop, points) if points > 1 else np.array([float(start)])


def chunk_bounds(points: int, chunks: int) -> list[tuple[int, int]]:
    """Contiguous index ranges [i0, i1) of ``chunks`` near-equal parts of ``points`` values."""
    if not 1 <= chunks <= points:
        raise ConfigError(f"dynamics: chunks = {chunks} (allowed: 1..{points}, the number of points)")
    edges = np.linspace(0, points, chunks + 1).round().astype(int)
    return [(int(edges[i]), int(edges[i + 1])) for i in range(chunks)]


def check_sweeps(sweeps: dict) -> None:
    """Every sweep of ``dynamics.sweeps`` has an increasing range and no more chunks than points
    (the regime map is cut along ζ); raises :class:`ConfigError` naming the sweep."""
    for name, spec in sweeps.items():
        try:
            if name == "regime":
                sweep_values(**spec["omega"])
                chunk_bounds(sweep_values(**spec["zeta"]).size, spec["chunks"])
            else:
                chunk_bounds(sweep_values(**spec["range"]).size, spec["chunks"])
        except ConfigError as exc:
            reason = str(exc).removeprefix("dynamics: ")
            raise ConfigError(f"config dynamics.sweeps.{name}: {reason}") from exc

