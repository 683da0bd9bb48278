"""The handles every plotting function returns."""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["PlotHandles", "new_axes"]


@dataclass(frozen=True, eq=False)
class PlotHandles:
    """Figure, axes and artists drawn by a plotting function.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
    axes : tuple of matplotlib.axes.Axes
    artists : tuple
        Lines, bar containers, ... in the order drawn.
    legend : matplotlib.legend.Legend or None
    """

    figure: object
    axes: tuple
    artists: tuple = field(default_factory=tuple)
    legend: object = None


def new_axes(ax=None):
    """``ax`` and its figure, or a new figure with one axes (no pyplot state)."""
    if ax is not None:
        return ax.figure, ax
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.0, 4.5), layout="constrained")
    return fig, fig.add_subplot()
