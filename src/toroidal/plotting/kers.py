"""KERS indices as grouped bars (Fig. 7)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from toroidal.plotting.handles import PlotHandles, new_axes
from toroidal.plotting.variator import VARIATOR_COLOURS

__all__ = ["plot_kers_bars"]

_METRICS = {
    "kers_boost": "KERS boost [%]",
    "round_trip_efficiency": "round-trip efficiency [%]",
}


def plot_kers_bars(
    results: Mapping,
    *,
    metric: str = "kers_boost",
    cycles: Sequence[str] | None = None,
    variators: Sequence[str] | None = None,
    cycle_labels: Mapping[str, str] | None = None,
    article: Mapping | None = None,
    ax=None,
    legend: bool = True,
) -> PlotHandles:
    """One group of bars per cycle, one bar per variator, values in per cent.

    Parameters
    ----------
    results : mapping (cycle, variator) -> object with ``kers_boost`` and ``round_trip_efficiency``
        :class:`~toroidal.kers.KersResult` or :class:`~toroidal.paper.KersCase`. [-]
    metric : {"kers_boost", "round_trip_efficiency"}
    cycles, variators : sequence of str, optional
        Order of the groups and bars (as found in ``results`` by default).
    cycle_labels : mapping, optional
        Display names of the cycles.
    article : mapping (cycle, variator) -> float, optional
        The article's values in per cent, drawn as black markers on the bars.
    ax : matplotlib Axes, optional
    legend : bool, optional

    Returns
    -------
    PlotHandles
    """
    if metric not in _METRICS:
        raise ValueError(f"metric must be one of {tuple(_METRICS)}, got {metric!r}")
    cycles = list(dict.fromkeys(c for c, _ in results)) if cycles is None else list(cycles)
    variators = list(dict.fromkeys(v for _, v in results)) if variators is None else list(variators)
    cycle_labels = dict(cycle_labels or {})
    fig, ax = new_axes(ax)
    width = 0.8 / len(variators)
    x = np.arange(len(cycles))
    artists = []
    for j, v in enumerate(variators):
        values = np.array([100.0 * getattr(results[c, v], metric) for c in cycles])
        pos = x + (j - (len(variators) - 1) / 2) * width
        bars = ax.bar(pos, values, width * 0.9, label=v.upper(), color=VARIATOR_COLOURS.get(v))
        ax.bar_label(bars, fmt="%.1f", fontsize="small", padding=2)
        artists.append(bars)
        if article:
            ref = [(p, article[c, v]) for p, c in zip(pos, cycles, strict=True) if (c, v) in article]
            if ref:
                px, py = zip(*ref, strict=True)
                (m,) = ax.plot(px, py, linestyle="none", marker="_", markersize=18, markeredgewidth=2.5, color="black",
                               label="article" if j == 0 else None)
                artists.append(m)
    ax.set_xticks(x, [cycle_labels.get(c, c) for c in cycles])
    ax.set_ylabel(_METRICS[metric])
    ax.set_ylim(0.0, ax.get_ylim()[1] * 1.12)
    ax.grid(True, axis="y", alpha=0.3)
    leg = ax.legend(fontsize="small", loc="upper right") if legend else None
    return PlotHandles(fig, (ax,), tuple(artists), leg)
