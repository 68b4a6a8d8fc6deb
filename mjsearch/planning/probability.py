"""The region probability map and its update after coverage (paper Sec. 3.3).

A map ``p`` is a vector over the ``J`` regions: ``p_j ≥ 0`` and the
unsearched regions (``p_j > 0``) sum to 1. When a robot finishes covering
region ``i`` (eq. 3.3)::

    p_i ← 0;   p_j ← p_j / (1 − p_i)   for j ≠ i

Finding a target does not change the map. When every region has been covered
and targets remain (missed detections), the map is reset to the prior
(event ``map_reset``, design/SEARCH_SPEC.md): the ``"reset"`` update.

The ``"bayes"`` update (beyond the paper) takes the detection probability ``P``
(0 < P ≤ 1) of one coverage into account: a covered region keeps what a coverage
that found nothing leaves of it, and the others are renormalised by the same
denominator, so the map still sums to 1::

    p_i ← p_i (1 − P) / (1 − p_i P);   p_j ← p_j / (1 − p_i P)   for j ≠ i

With ``P = 1`` it is eq. 3.3; then, as with ``"reset"``, a map with nothing left
is reset to the prior. Pure NumPy.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

PROB_TOL = 1e-6
"""Tolerance on ``Σ p_j = 1`` (SEARCH_SPEC, WORLD_FORMAT)."""
MAP_UPDATES = ("reset", "bayes")
"""Map updates after a coverage: eq. 3.3 with a reset to the prior, or Bayes' rule."""


def check_detection_prob(value: float) -> float:
    """``value`` as a float if it is a detection probability (0 < P ≤ 1), else ValueError."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"detection_prob must be a number in (0, 1], got {value!r}")
    if not 0.0 < value <= 1.0:  # NaN fails too
        raise ValueError(f"detection_prob must be in (0, 1], got {value!r}")
    return float(value)


def check_distribution(p: ArrayLike, *, name: str = "prior", size: int | None = None) -> np.ndarray:
    """Return ``p`` as a float vector, or raise ``ValueError`` saying what is wrong.

    ``p`` must be 1-D (length ``size`` if given), finite, non-negative, and its
    positive entries must sum to 1 within ``PROB_TOL``. The result may share
    memory with ``p``; it is never written to here.
    """
    try:
        a = np.asarray(p, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a vector of numbers, one per region: {exc}") from None
    if a.ndim != 1 or a.size == 0:
        raise ValueError(
            f"{name} must be a non-empty 1-D vector (one entry per region), got shape {a.shape}"
        )
    if size is not None and a.shape[0] != size:
        raise ValueError(
            f"{name} has {a.shape[0]} entries but there are {size} regions; give one per region"
        )
    # Fast path: one min and one sum; diagnose only when something is off.
    s = float(a.sum())
    if a.min() >= 0.0 and np.isfinite(s) and abs(s - 1.0) <= PROB_TOL:
        return a
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        j = int(bad[0])
        raise ValueError(
            f"{name}[{j}] = {a[j]} is not finite; probabilities must be numbers in [0, 1]"
        )
    neg = np.flatnonzero(a < 0)
    if neg.size:
        j = int(neg[0])
        raise ValueError(f"{name}[{j}] = {a[j]:.6g} is negative; probabilities must be ≥ 0")
    raise ValueError(
        f"{name} sums to {s:.9g} over its positive entries, not 1 (tolerance {PROB_TOL:g}); "
        "divide it by its sum"
    )


def validate_prior(prior: ArrayLike, *, size: int | None = None) -> np.ndarray:
    """Validate a prior map ``p̃`` and return a read-only float copy of it."""
    a = np.array(check_distribution(prior, name="prior", size=size), dtype=float)
    a.setflags(write=False)
    return a


def after_coverage(p: ArrayLike, region: int) -> np.ndarray:
    """The map after ``region`` has been covered (eq. 3.3), as a new array.

    The divisor ``1 − p_i`` is computed as ``Σ_{j≠i} p_j`` (equal for a
    normalised map, and free of cancellation when ``p_i`` is close to 1).
    If no other region is unsearched the result is all zeros.
    """
    out = np.array(p, dtype=float)
    if out.ndim != 1 or not 0 <= region < out.shape[0]:
        raise ValueError(f"region {region} is not an index of a map with shape {out.shape}")
    out[region] = 0.0
    rest = out.sum()
    if rest > 0.0:
        out /= rest
    return out


def after_search(p: ArrayLike, region: int, detection_prob: float = 1.0) -> np.ndarray:
    """The map after a coverage of ``region`` that found nothing, by Bayes' rule, when
    a coverage detects a target there with probability ``detection_prob`` (``P``)::

        p_i ← p_i (1 − P) / (1 − p_i P);   p_j ← p_j / (1 − p_i P)

    The denominator is computed as the sum of the updated entries (``1 − p_i P`` for
    a normalised map), so the result sums to 1; with ``P = 1`` the operations, and
    the result bit for bit, are :func:`after_coverage`'s (all zeros when nothing
    else is unsearched). Returns a new array.
    """
    keep = 1.0 - check_detection_prob(detection_prob)
    out = np.array(p, dtype=float)
    if out.ndim != 1 or not 0 <= region < out.shape[0]:
        raise ValueError(f"region {region} is not an index of a map with shape {out.shape}")
    out[region] *= keep
    rest = out.sum()
    if rest > 0.0:
        out /= rest
    return out


class ProbabilityMap:
    """The search's current map ``p`` over regions, starting at the prior ``p̃``.

    ``update`` is ``"reset"`` (eq. 3.3) or ``"bayes"`` (:func:`after_search` with
    ``detection_prob``); either resets to the prior when nothing is left.
    """

    def __init__(
        self, prior: ArrayLike, *, update: str = "reset", detection_prob: float = 1.0
    ) -> None:
        if update not in MAP_UPDATES:
            raise ValueError(f"map update must be one of {MAP_UPDATES}, got {update!r}")
        self.update = update
        self.detection_prob = check_detection_prob(detection_prob)
        self._prior = validate_prior(prior)
        self._p = self._prior.copy()
        self._view = self._p.view()
        self._view.setflags(write=False)
        self.resets = 0

    @property
    def prior(self) -> np.ndarray:
        """The prior ``p̃`` (read-only)."""
        return self._prior

    @property
    def p(self) -> np.ndarray:
        """The current map (read-only view; it changes as regions are covered)."""
        return self._view

    @property
    def n_regions(self) -> int:
        return int(self._p.shape[0])

    def unsearched(self) -> np.ndarray:
        """Boolean mask of regions with ``p_j > 0``."""
        return self._p > 0.0

    def mark_covered(self, region: int, *, targets_remain: bool = True) -> bool:
        """Apply the map's update for ``region`` (eq. 3.3, or Bayes' rule); reset to
        the prior if nothing is left.

        Returns True when the map was reset (every region covered while targets
        remain): the caller records the ``map_reset`` event.
        """
        if self.update == "bayes":
            self._p[:] = after_search(self._p, region, self.detection_prob)
        else:
            self._p[:] = after_coverage(self._p, region)
        if targets_remain and not np.any(self._p > 0.0):
            self.reset()
            return True
        return False

    def reset(self) -> None:
        """Set the map back to the prior."""
        self._p[:] = self._prior
        self.resets += 1
