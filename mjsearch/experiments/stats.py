"""Small, pure statistics for the experiment report.

Choices, fixed for every cell (never tuned per cell):

- Mean and variance as the paper reports them; variance and standard deviation
  with ``ddof = 1`` (undefined, ``None``, below two values).
- 95 % confidence interval of a statistic by the percentile bootstrap:
  ``BOOTSTRAP_RESAMPLES`` resamples with replacement, drawn by a fresh
  ``numpy.random.default_rng(BOOTSTRAP_SEED)`` for every interval (so an
  interval never depends on which other intervals were computed before it).
  The resample indices are ``rng.integers(0, n, size=(resamples, n))``, shared
  by all samples of one call (paired samples stay paired); the bounds are
  ``numpy.percentile`` (linear) at 2.5 % and 97.5 %. Resamples where the
  statistic is undefined (NaN, e.g. a zero variance in a ratio) are dropped.
- Paired comparison: ``scipy.stats.wilcoxon`` (two-sided, ``zero_method =
  "wilcox"``: zero differences are dropped, ``method = "auto"``: in SciPy 1.17
  an exact distribution without ties or zeros for up to 50 pairs, otherwise a
  permutation test over all sign flips up to 13 pairs, otherwise the normal
  approximation without continuity correction). No p value when every
  difference is zero or there are no pairs.
- Significance: ``p < ALPHA`` (0.01), per comparison, uncorrected.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass

import numpy as np
from scipy import stats

BOOTSTRAP_SEED = 0
BOOTSTRAP_RESAMPLES = 10_000
CONFIDENCE = 0.95
ALPHA = 0.01


def _mean(x: np.ndarray) -> np.ndarray:
    return x.mean(axis=-1)


def bootstrap_ci(
    *samples: Sequence[float],
    statistic: Callable[..., np.ndarray] = _mean,
    seed: int = BOOTSTRAP_SEED,
    resamples: int = BOOTSTRAP_RESAMPLES,
    confidence: float = CONFIDENCE,
) -> tuple[float, float] | None:
    """Percentile-bootstrap interval of ``statistic`` over equal-length samples.

    ``statistic`` takes one ``(resamples, n)`` array per sample and returns
    ``(resamples,)`` values (default: the mean of the one sample). The samples
    are resampled with the same indices (paired). ``None`` for empty samples.
    """
    arrays = [np.asarray(s, dtype=float) for s in samples]
    if not arrays:
        raise ValueError("bootstrap_ci needs at least one sample")
    n = arrays[0].size
    if any(a.ndim != 1 or a.size != n for a in arrays):
        raise ValueError("bootstrap_ci: the samples must be 1-D and of equal length")
    if n == 0:
        return None
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, n, size=(resamples, n))
    with np.errstate(divide="ignore", invalid="ignore"):
        values = np.asarray(statistic(*(a[idx] for a in arrays)), dtype=float)
    values = values[~np.isnan(values)]
    if values.size == 0:
        return None
    tail = 100.0 * (1.0 - confidence) / 2.0
    low, high = np.percentile(values, [tail, 100.0 - tail])
    return float(low), float(high)


@dataclass(frozen=True, kw_only=True)
class Summary:
    """``n``, mean, variance and sd (ddof = 1), and the bootstrap CI of the mean."""

    n: int
    mean: float | None
    variance: float | None
    sd: float | None
    ci_low: float | None
    ci_high: float | None

    def to_dict(self) -> dict:
        return asdict(self)


def describe(values: Sequence[float], **bootstrap) -> Summary:
    """The summary of ``values``; ``bootstrap`` passes seed/resamples/confidence on."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        return Summary(n=0, mean=None, variance=None, sd=None, ci_low=None, ci_high=None)
    var = float(np.var(x, ddof=1)) if x.size > 1 else None
    ci = bootstrap_ci(x, **bootstrap)
    return Summary(
        n=int(x.size),
        mean=float(x.mean()),
        variance=var,
        sd=None if var is None else float(np.sqrt(var)),
        ci_low=ci[0],
        ci_high=ci[1],
    )


def pair_by_seed(
    a: Mapping[int, float], b: Mapping[int, float]
) -> tuple[list[int], np.ndarray, np.ndarray]:
    """The seeds in both maps (sorted) and the two aligned value arrays."""
    seeds = sorted(set(a) & set(b))
    return seeds, np.array([a[s] for s in seeds], float), np.array([b[s] for s in seeds], float)


@dataclass(frozen=True, kw_only=True)
class Paired:
    """A paired Wilcoxon signed-rank test of ``x`` against ``y``.

    ``mean_diff`` is the mean of ``x - y``; ``n_nonzero`` the pairs that enter
    the ranks; ``statistic`` and ``p`` are ``None`` when no test is possible.
    ``min_p`` is the smallest p that ``n_nonzero`` pairs can give (``2 ** (1 - n)``
    for the exact test): below 8 pairs no result reaches p < 0.01.
    """

    n_pairs: int
    n_nonzero: int
    mean_diff: float | None
    statistic: float | None
    p: float | None
    method: str
    min_p: float

    def to_dict(self) -> dict:
        return asdict(self)


def _method(d: np.ndarray) -> str:
    """SciPy 1.17's choice under ``method="auto"`` (for the report's record)."""
    nonzero = d[d != 0]
    ties = np.unique(np.abs(nonzero)).size < nonzero.size
    if d.size > 50:
        return "normal approximation"
    if not ties and nonzero.size == d.size:
        return "exact"
    if d.size <= 13:
        return "permutation (all sign flips)"
    return "normal approximation"


def paired_wilcoxon(x: Sequence[float], y: Sequence[float]) -> Paired:
    """Two-sided Wilcoxon signed-rank test of aligned pairs (zeros dropped)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.shape != y.shape or x.ndim != 1:
        raise ValueError("paired_wilcoxon: x and y must be 1-D and aligned")
    d = x - y
    nonzero = int(np.count_nonzero(d))
    if nonzero == 0:
        why = "no pairs" if d.size == 0 else "all differences zero"
        mean = float(d.mean()) if d.size else None
        return Paired(
            n_pairs=int(d.size),
            n_nonzero=0,
            mean_diff=mean,
            statistic=None,
            p=None,
            method=why,
            min_p=1.0,
        )
    res = stats.wilcoxon(x, y, zero_method="wilcox", alternative="two-sided", method="auto")
    return Paired(
        n_pairs=int(d.size),
        n_nonzero=nonzero,
        mean_diff=float(d.mean()),
        statistic=float(res.statistic),
        p=float(res.pvalue),
        method=_method(d),
        min_p=min(1.0, 2.0 ** (1 - nonzero)),
    )


def order_verdict(mean_diff: float | None, p: float | None, alpha: float = ALPHA) -> str:
    """The verdict on a claim "x < y" from the paired mean of ``x - y`` and ``p``.

    ``"holds"`` (x lower, p < alpha), ``"same order, not significant"``,
    ``"reversed"`` (x higher, p < alpha), ``"reversed, not significant"``,
    ``"no difference"`` (mean difference zero) or ``"no data"``.
    """
    if mean_diff is None:
        return "no data"
    if mean_diff == 0:
        return "no difference"
    significant = p is not None and p < alpha
    if mean_diff > 0:
        return "reversed" if significant else "reversed, not significant"
    return "holds" if significant else "same order, not significant"
