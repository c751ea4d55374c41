"""Truncated Fourier series of mesh-periodic quantities: least-squares fits and order selection.

A quantity sampled over one mesh cycle (mesh stiffness k, loaded transmission error e) is
represented as in Wang et al. (2024), section "Loaded TE" and "EMF and TVMS":

    y(ψ) = y_m + Σ_{i=1..n} [ y_ai cos(iψ) + y_bi sin(iψ) ],      ψ = Ω t

with Ω = 2π f_mesh the mesh circular frequency (rad/s) and ψ the mesh phase (rad). On a meshing
artefact the phase is ψ = z1·φ1 (φ1 the pinion roll angle, rad), so t = 0 is the roll position
φ1 = 0 at the reference speed.

Fit: ordinary least squares on the 2n + 1 columns [1, cos ψ, …, cos nψ, sin ψ, …, sin nψ]
(e.g. Press et al., Numerical Recipes, 3rd ed., §15.4, general linear least squares). For N
uniformly spaced samples over one period the columns are orthogonal, so the least-squares
coefficients equal the discrete Fourier coefficients (Oppenheim & Schafer, Discrete-Time Signal
Processing, ch. 8) as long as 2n + 1 ≤ N; :func:`dft_coefficients` gives them independently and
:func:`dft_deviation` compares the two.

Goodness of fit (Montgomery & Runger, Applied Statistics and Probability for Engineers,
chapter on multiple linear regression):

    R²     = 1 − SS_res / SS_tot,     SS_res = Σ (y_j − ŷ_j)²,   SS_tot = Σ (y_j − ȳ)²
    R²_adj = 1 − (1 − R²) (N − 1) / (N − p),       p = 2n + 1 fitted parameters
    RMS    = sqrt(SS_res / N)

Amplitude / initial-phase form (this module's convention, used in tables and docstrings):

    y_ai cos(iψ) + y_bi sin(iψ) = A_i sin(iψ + φ_i),   A_i = sqrt(y_ai² + y_bi²),
    φ_i = atan2(y_ai, y_bi)     (so y_ai = A_i sin φ_i, y_bi = A_i cos φ_i).

Order selection (:func:`select_order`): rule ``"r2_threshold"`` (default) takes the smallest n
with R² ≥ threshold; if no order up to the largest fitted one reaches it, the order is chosen by
the fallback and flagged: ``"adjusted_r2_max"`` (default; the order of the largest adjusted R²,
i.e. of the smallest unbiased residual variance SS_res/(N − p)) or ``"max_order"`` (the largest
fitted order, which with noisy data also fits the noise). Rule ``"adjusted_r2_max"`` takes the
order of the largest adjusted R² (smallest n on ties), flagged when its R² is below the threshold.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .config import ConfigError

RULES = ("r2_threshold", "adjusted_r2_max")
FALLBACKS = ("adjusted_r2_max", "max_order")


class FourierError(ValueError):
    """Input that cannot be fitted (too few samples, non-finite values, bad order)."""


@dataclass(frozen=True)
class FourierFit:
    """One fitted truncated series of order n = ``cos.size`` and its goodness of fit."""

    mean: float  # y_m, units of y
    cos: np.ndarray  # (n,) y_ai
    sin: np.ndarray  # (n,) y_bi
    r2: float
    adj_r2: float  # NaN when N == p (no degrees of freedom left)
    rms: float  # RMS residual, units of y

    @property
    def order(self) -> int:
        return int(self.cos.size)

    def amplitude_phase(self) -> tuple[np.ndarray, np.ndarray]:
        return amplitude_phase(self.cos, self.sin)

    def __call__(self, phase, derivative: int = 0, omega: float = 1.0) -> np.ndarray:
        return evaluate(self.mean, self.cos, self.sin, phase, derivative=derivative, omega=omega)


def _check_order(order: int, n_samples: int) -> int:
    if int(order) != order or order < 0:
        raise FourierError(f"Fourier order must be an integer >= 0, got {order}")
    order = int(order)
    if 2 * order + 1 > n_samples:
        raise FourierError(
            f"Fourier order {order} needs 2n+1 = {2 * order + 1} parameters but only {n_samples} "
            f"samples are given (allowed: order <= {(n_samples - 1) // 2})"
        )
    return order


def _as_samples(phase, values) -> tuple[np.ndarray, np.ndarray]:
    phase = np.asarray(phase, dtype=float)
    values = np.asarray(values, dtype=float)
    if phase.ndim != 1 or values.shape != phase.shape:
        raise FourierError(f"phase and values must be 1-D of equal length, got shapes "
                           f"{phase.shape} and {values.shape}")
    if not (np.all(np.isfinite(phase)) and np.all(np.isfinite(values))):
        raise FourierError("phase and values must be finite")
    return phase, values


def design_matrix(phase, order: int) -> np.ndarray:
    """Columns [1, cos ψ, …, cos nψ, sin ψ, …, sin nψ] at the phases ψ (rad); shape (N, 2n+1)."""
    phase = np.asarray(phase, dtype=float)
    i = np.arange(1, order + 1)
    arg = np.multiply.outer(phase, i)
    return np.column_stack([np.ones_like(phase), np.cos(arg), np.sin(arg)])


def goodness(values, fitted, n_params: int) -> tuple[float, float, float]:
    """(R², adjusted R², RMS residual) of a fit with ``n_params`` parameters (intercept included).

    A constant signal (SS_tot = 0 up to round-off) that is reproduced exactly counts as R² = 1.
    Adjusted R² is NaN when N == n_params.
    """
    values = np.asarray(values, dtype=float)
    resid = values - np.asarray(fitted, dtype=float)
    n = values.size
    ss_res = float(resid @ resid)
    dev = values - values.mean()
    ss_tot = float(dev @ dev)
    scale = float(np.max(np.abs(values))) if n else 0.0
    tiny = n * (64 * np.finfo(float).eps * scale) ** 2
    if ss_tot <= tiny:
        r2 = 1.0 if ss_res <= tiny else -np.inf
    else:
        r2 = 1.0 - ss_res / ss_tot
    adj = 1.0 - (1.0 - r2) * (n - 1) / (n - n_params) if n > n_params else np.nan
    return r2, float(adj), float(np.sqrt(ss_res / n))


def fit_fourier(phase, values, order: int) -> FourierFit:
    """Least-squares truncated Fourier series of ``order`` n through samples (ψ_j, y_j).

    Raises :class:`FourierError` when 2n + 1 exceeds the number of samples, or when the phases
    do not determine the 2n + 1 coefficients (rank-deficient design matrix).
    """
    phase, values = _as_samples(phase, values)
    order = _check_order(order, phase.size)
    a = design_matrix(phase, order)
    coef, _, rank, _ = np.linalg.lstsq(a, values, rcond=None)
    if rank < a.shape[1]:
        raise FourierError(f"the {phase.size} sample phases do not determine a Fourier series of order "
                           f"{order} (design matrix rank {rank} < {a.shape[1]})")
    r2, adj, rms = goodness(values, a @ coef, a.shape[1])
    return FourierFit(float(coef[0]), coef[1:order + 1].copy(), coef[order + 1:].copy(), r2, adj, rms)


def fit_orders(phase, values, max_order: int) -> list[FourierFit]:
    """Fits of orders n = 1..max_order (each an independent least-squares fit)."""
    phase, values = _as_samples(phase, values)
    _check_order(max_order, phase.size)
    if max_order < 1:
        raise FourierError(f"max_order must be >= 1, got {max_order}")
    return [fit_fourier(phase, values, n) for n in range(1, max_order + 1)]


def is_uniform_period(phase, rtol: float = 1e-9) -> bool:
    """True when the phases are uniformly spaced and N steps span exactly 2π (end point excluded)."""
    phase = np.asarray(phase, dtype=float)
    if phase.size < 2:
        return False
    step = np.diff(phase)
    h = 2 * np.pi / phase.size
    return bool(np.all(np.abs(step - h) <= rtol * h))


def dft_coefficients(phase, values, order: int) -> tuple[float, np.ndarray, np.ndarray]:
    """(y_m, y_a, y_b) of order n from the DFT of uniform samples ψ_j = ψ_0 + 2πj/N over one period.

    With Y_i = Σ_j y_j exp(−2πi·ij/N):  y_m = Re Y_0 / N and
    y_ai − i y_bi = (2/N) Y_i exp(−i·iψ_0)   for 1 ≤ i < N/2 (no aliasing).
    """
    phase, values = _as_samples(phase, values)
    if not is_uniform_period(phase):
        raise FourierError("DFT coefficients need uniformly spaced phases over exactly one period")
    order = _check_order(order, phase.size)
    y = np.fft.rfft(values)
    n = values.size
    i = np.arange(1, order + 1)
    c = 2.0 / n * y[1:order + 1] * np.exp(-1j * i * phase[0])
    return float(y[0].real / n), c.real.copy(), -c.imag.copy()


def dft_deviation(phase, values, fit: FourierFit) -> float:
    """Largest |least-squares − DFT| coefficient difference, relative to max(|y|) of the data."""
    mean, ca, cb = dft_coefficients(phase, values, fit.order)
    scale = float(np.max(np.abs(values))) or 1.0
    diff = max(abs(mean - fit.mean), float(np.max(np.abs(ca - fit.cos), initial=0.0)),
               float(np.max(np.abs(cb - fit.sin), initial=0.0)))
    return diff / scale


def amplitude_phase(cos, sin) -> tuple[np.ndarray, np.ndarray]:
    """A_i, φ_i (rad) with y_ai cos(iψ) + y_bi sin(iψ) = A_i sin(iψ + φ_i); φ_i = atan2(y_ai, y_bi)."""
    cos = np.asarray(cos, dtype=float)
    sin = np.asarray(sin, dtype=float)
    return np.hypot(cos, sin), np.arctan2(cos, sin)


def evaluate(mean, cos, sin, phase, derivative: int = 0, omega: float = 1.0) -> np.ndarray:
    """The series or its time derivative at mesh phases ψ = Ω t.

    derivative = 0: y(ψ); 1: dy/dt = Ω Σ i (−y_ai sin iψ + y_bi cos iψ);
    2: d²y/dt² = −Ω² Σ i² (y_ai cos iψ + y_bi sin iψ). ``omega`` is Ω (rad/s; 1 gives d/dψ).
    ``mean`` may be a scalar, ``cos``/``sin`` 1-D of the same length (trailing zeros allowed).
    """
    cos = np.asarray(cos, dtype=float)
    sin = np.asarray(sin, dtype=float)
    if cos.shape != sin.shape or cos.ndim != 1:
        raise FourierError(f"cos and sin coefficients must be 1-D of equal length, got {cos.shape}, "
                           f"{sin.shape}")
    if derivative not in (0, 1, 2):
        raise FourierError(f"derivative must be 0, 1 or 2, got {derivative}")
    phase = np.asarray(phase, dtype=float)
    i = np.arange(1, cos.size + 1, dtype=float)
    arg = np.multiply.outer(phase, i)
    c, s = np.cos(arg), np.sin(arg)
    if derivative == 0:
        return mean + c @ cos + s @ sin
    if derivative == 1:
        return omega * ((c * i) @ sin - (s * i) @ cos)
    return -omega**2 * ((c * i**2) @ cos + (s * i**2) @ sin)


def select_order(r2, adj_r2, rule: str = "r2_threshold", threshold: float = 0.999,
                 fallback: str = "adjusted_r2_max") -> tuple[int, bool]:
    """(selected order n, threshold_met) from R² and adjusted R² of the orders 1..N.

    ``r2[k]``, ``adj_r2[k]`` belong to order k + 1. ``threshold_met`` is R²(n) ≥ threshold
    (inclusive). With rule "r2_threshold" and no order reaching it, the ``fallback`` chooses n
    (returned with False): "adjusted_r2_max" the order of the largest adjusted R², "max_order" N.
    """
    r2 = np.asarray(r2, dtype=float)
    adj_r2 = np.asarray(adj_r2, dtype=float)
    if r2.ndim != 1 or r2.size == 0 or adj_r2.shape != r2.shape:
        raise FourierError("r2 and adj_r2 must be non-empty 1-D arrays of equal length")
    if rule not in RULES:
        raise FourierError(f"unknown order-selection rule '{rule}' (allowed: one of {list(RULES)})")
    if fallback not in FALLBACKS:
        raise FourierError(f"unknown order-selection fallback '{fallback}' "
                           f"(allowed: one of {list(FALLBACKS)})")
    hit = np.flatnonzero(r2 >= threshold)
    if rule == "r2_threshold" and hit.size:
        n = int(hit[0]) + 1
    elif rule == "r2_threshold" and fallback == "max_order":
        n = r2.size
    else:
        if np.all(np.isnan(adj_r2)):
            raise FourierError("adjusted R² is undefined for every order (no residual degrees of freedom)")
        n = int(np.nanargmax(adj_r2)) + 1
    return n, bool(r2[n - 1] >= threshold)


def check_params(params: dict, n_roll: int | None = None, n_roll_key: str | None = None) -> None:
    """Cross-key checks the schema cannot express; raise ConfigError naming the key and range.
    ``n_roll``: roll positions per mesh cycle of the meshing artefact, ``n_roll_key`` the config
    key that sets them (named in the message)."""
    n_max = params["max_order"]
    bad = [n for n in params["kept_orders"] if n > n_max]
    if bad:
        raise ConfigError(f"fourier.kept_orders: orders {bad} exceed fourier.max_order = {n_max} "
                          f"(allowed: 1..{n_max})")
    if n_roll is not None and 2 * n_max + 1 > n_roll:
        raise ConfigError(
            f"fourier.max_order = {n_max} needs 2n+1 = {2 * n_max + 1} samples per mesh cycle, the "
            f"meshing artefact has {n_roll} roll positions{f' ({n_roll_key})' if n_roll_key else ''} "
            f"(allowed: max_order <= {(n_roll - 1) // 2}, or more roll positions)"
        )
