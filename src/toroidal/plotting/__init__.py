"""Matplotlib figures of results (boundary layer, STYLE.md P14).

Every function takes result objects and an optional ``ax`` (or ``fig``), labels the axes with
display units, and returns :class:`PlotHandles`; none computes physics or calls ``show()``.
Import this package only where matplotlib is wanted: the library does not import it.
"""

from toroidal.plotting.handles import PlotHandles
from toroidal.plotting.kers import plot_kers_bars
from toroidal.plotting.paper_figures import figure_4, figure_5, figure_6, figure_7
from toroidal.plotting.variator import (
    plot_efficiency_curves,
    plot_optimal_efficiency,
    plot_traction_curves,
)

__all__ = [
    "PlotHandles",
    "figure_4",
    "figure_5",
    "figure_6",
    "figure_7",
    "plot_efficiency_curves",
    "plot_kers_bars",
    "plot_optimal_efficiency",
    "plot_traction_curves",
]
