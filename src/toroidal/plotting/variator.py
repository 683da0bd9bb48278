"""Variator curves: traction (t_out vs Cr), efficiency vs t_in, optimal efficiency vs ratio."""

from __future__ import annotations

from collections.abc import Sequence

from toroidal.plotting.handles import PlotHandles, new_axes

__all__ = ["VARIATOR_COLOURS", "plot_efficiency_curves", "plot_optimal_efficiency", "plot_traction_curves"]

#: Colours of the three article variators.
VARIATOR_COLOURS = {"dftv": "tab:blue", "shtv": "tab:green", "sftv": "tab:red"}


def _labels(curves, labels):
    if labels is None:
        return [f"{c.variator.upper()}, $s_{{rID}}$ = {c.geometric_ratio:g}" for c in curves]
    if len(labels) != len(curves):
        raise ValueError(f"labels: {len(labels)} given for {len(curves)} curves")
    return list(labels)


def _colours(curves, colours):
    if colours is None:
        return [VARIATOR_COLOURS.get(c.variator) for c in curves]
    if len(colours) != len(curves):
        raise ValueError(f"colours: {len(colours)} given for {len(curves)} curves")
    return list(colours)


def plot_traction_curves(
    curves: Sequence, *, ax=None, labels=None, colours=None, creep_limit: float | None = 0.08, legend: bool = True
) -> PlotHandles:
    """Output torque coefficient against total creep (Figs. 4a, 5a).

    Parameters
    ----------
    curves : sequence of TractionCurve
    ax : matplotlib Axes, optional
    labels, colours : sequence of str, optional
        One per curve; variator and ratio / the variator colours by default.
    creep_limit : float or None, optional
        Upper limit of the creep axis (the last points near saturation run to large creeps). [-]
    legend : bool, optional

    Returns
    -------
    PlotHandles
    """
    fig, ax = new_axes(ax)
    lines = []
    for c, label, colour in zip(curves, _labels(curves, labels), _colours(curves, colours), strict=True):
        # computed points only: with bearing losses the curve does not pass through the origin
        (line,) = ax.plot(c.creep_total, c.output_torque_coefficient, label=label, color=colour, marker=".", markersize=3)
        lines.append(line)
    ax.set_xlabel("total creep $C_r$ [-]")
    ax.set_ylabel("output torque coefficient $t_{out}$ [-]")
    if creep_limit is not None:
        ax.set_xlim(0.0, creep_limit)
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    leg = ax.legend(loc="lower right", fontsize="small") if legend else None
    return PlotHandles(fig, (ax,), tuple(lines), leg)


def plot_efficiency_curves(
    curves: Sequence, *, ax=None, labels=None, colours=None, efficiency_range=(0.8, 1.0), legend: bool = True
) -> PlotHandles:
    """Efficiency against input torque coefficient (Figs. 4b, 5b).

    Parameters
    ----------
    curves : sequence of TractionCurve
    ax : matplotlib Axes, optional
    labels, colours : sequence of str, optional
    efficiency_range : (float, float) or None, optional
        Limits of the efficiency axis (the efficiency falls steeply at saturation). [-]
    legend : bool, optional

    Returns
    -------
    PlotHandles
    """
    fig, ax = new_axes(ax)
    lines = []
    for c, label, colour in zip(curves, _labels(curves, labels), _colours(curves, colours), strict=True):
        (line,) = ax.plot(c.input_torque_coefficient, c.efficiency, label=label, color=colour, marker=".", markersize=3)
        lines.append(line)
    ax.set_xlabel("input torque coefficient $t_{in}$ [-]")
    ax.set_ylabel("efficiency $\\nu$ [-]")
    if efficiency_range is not None:
        ax.set_ylim(*efficiency_range)
    ax.set_xlim(left=0.0)
    ax.grid(True, alpha=0.3)
    leg = ax.legend(loc="lower left", fontsize="small") if legend else None
    return PlotHandles(fig, (ax,), tuple(lines), leg)


def plot_optimal_efficiency(curves: Sequence, *, ax=None, labels=None, colours=None, legend: bool = True) -> PlotHandles:
    """Efficiency at the optimal input torque against the geometric ratio (Fig. 6).

    Parameters
    ----------
    curves : sequence of OptimalEfficiencyCurve
    ax : matplotlib Axes, optional
    labels, colours : sequence of str, optional
        Variator names (with "reverse" for reverse power flow) / variator colours by default.
    legend : bool, optional

    Returns
    -------
    PlotHandles
    """
    fig, ax = new_axes(ax)
    if labels is None:
        labels = [c.variator.upper() + (" (reverse)" if c.reverse else "") for c in curves]
    colours = [VARIATOR_COLOURS.get(c.variator) for c in curves] if colours is None else colours
    lines = []
    for c, label, colour in zip(curves, labels, colours, strict=True):
        (line,) = ax.plot(c.geometric_ratio, c.efficiency, label=label, color=colour, marker="o", markersize=3,
                          linestyle="--" if c.reverse else "-")
        lines.append(line)
    ax.set_xlabel("geometric ratio $s_{rID}$ [-]")
    ax.set_ylabel("optimal efficiency $\\nu_{opt}$ [-]")
    ax.grid(True, alpha=0.3)
    leg = ax.legend(loc="best", fontsize="small") if legend else None
    return PlotHandles(fig, (ax,), tuple(lines), leg)
