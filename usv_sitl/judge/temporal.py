"""The few temporal operators the rules need, over sampled signals, with robustness: a check
"always margin >= 0 over these samples" holds with robustness ``min(margin)`` (how far the run
stayed from breaking it, negative by how much it broke it), as in the quantitative semantics of
signal temporal logic (Donze and Maler 2010) that Krasowski and Althoff (2021) use for the
COLREGs. Masks select the samples of an interval; indices are sample numbers."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True)
class Robustness:
    """``value`` of the worst sample, ``worst`` its index, ``first_breach`` the first sample
    where the margin went negative (None if it never did)."""

    value: float
    worst: int
    first_breach: int | None

    @property
    def holds(self) -> bool:
        return self.value >= 0.0


def always(margin: np.ndarray, mask: np.ndarray) -> Robustness | None:
    """Robustness of "always ``margin >= 0``" over the masked samples (None if none)."""
    idx = np.nonzero(mask)[0]
    if len(idx) == 0:
        return None
    values = margin[idx]
    k = int(np.argmin(values))
    breached = np.nonzero(values < 0.0)[0]
    return Robustness(
        float(values[k]), int(idx[k]), int(idx[breached[0]]) if len(breached) else None
    )


def first(mask: np.ndarray, start: int = 0, stop: int | None = None) -> int | None:
    """The first index in ``[start, stop)`` where ``mask`` holds."""
    hits = np.nonzero(mask[start:stop])[0]
    return int(start + hits[0]) if len(hits) else None


def last(mask: np.ndarray, start: int, stop: int) -> int | None:
    """The last index in ``[start, stop)`` where ``mask`` holds."""
    hits = np.nonzero(mask[start:stop])[0]
    return int(start + hits[-1]) if len(hits) else None


def sustained(mask: np.ndarray, samples: int) -> np.ndarray:
    """True at ``i`` when ``mask`` holds for ``samples`` consecutive samples from ``i`` on."""
    if samples <= 1:
        return mask.copy()
    if len(mask) < samples:
        return np.zeros_like(mask, dtype=bool)
    run = np.convolve(mask.astype(int), np.ones(samples, dtype=int), mode="valid") == samples
    return np.concatenate([run, np.zeros(samples - 1, dtype=bool)])


def runs_touching(mask: np.ndarray, keep: np.ndarray, longer_than: int) -> np.ndarray:
    """``mask`` with each of its runs (of consecutive True) kept whole if it holds a ``keep``
    sample anywhere or is more than ``longer_than`` samples long, dropped whole otherwise."""
    if not mask.any():
        return mask.copy()
    starts = mask & ~np.concatenate([[False], mask[:-1]])
    label = np.cumsum(starts) * mask  # 1, 2, ... per run, 0 outside
    lengths = np.bincount(label)
    kept = np.union1d(label[mask & keep], np.nonzero(lengths > longer_than)[0])
    return mask & np.isin(label, kept[kept > 0])


def window(n: int, start: int, stop: int) -> np.ndarray:
    """The mask of samples ``[start, stop)`` of ``n``."""
    mask = np.zeros(n, dtype=bool)
    mask[max(start, 0) : max(stop, 0)] = True
    return mask


def samples(t_s: np.ndarray, seconds: float) -> int:
    """How many samples of the series ``t_s`` make ``seconds`` (at least one)."""
    if len(t_s) < 2:
        return 1
    step = float(np.median(np.diff(t_s)))
    return max(1, round(seconds / max(step, 1e-6)))
