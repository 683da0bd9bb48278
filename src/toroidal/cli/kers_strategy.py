"""The ``--strategy`` option of ``toroidal kers``: greedy, the DP optimum, or a named causal rule.

Only argparse/stdlib at the top; the physics is imported inside :func:`run` (``docs/dp.md``).
"""

from __future__ import annotations

__all__ = ["STRATEGY_CHOICES", "add_arguments", "run"]

#: Names accepted by ``--strategy`` (the causal ones are in toroidal.kers.strategies_dp.CAUSAL_STRATEGIES).
STRATEGY_CHOICES = ("greedy", "dp", "slip-aware")


def add_arguments(parser) -> None:
    """Add ``--strategy``, ``--dp-state-nodes`` and ``--dp-control-nodes`` to the ``kers`` parser."""
    parser.add_argument(
        "--strategy",
        choices=STRATEGY_CHOICES,
        default="greedy",
        help=(
            "KERS control: greedy (default), dp (the optimum by dynamic programming, at the final "
            "multiplier ratio of greedy, with its forward replay) or slip-aware (a causal rule "
            "that does not boost through a badly slipping clutch); see docs/dp.md"
        ),
    )
    parser.add_argument(
        "--dp-state-nodes", type=int, default=None,
        help="flywheel state nodes of the DP (uniform in energy), >= 3; 200 by default",
    )
    parser.add_argument(
        "--dp-control-nodes", type=int, default=None,
        help="torque-share nodes of the DP in [0, 1], >= 2; 41 by default",
    )


def _print_json(obj) -> None:
    from toroidal.jsonable import dumps

    print(dumps(obj, indent=2))


def _print_text(result, summary, optimised) -> None:
    rt = "n/a" if summary["round_trip_efficiency"] is None else f"{100 * result.round_trip_efficiency:.2f} %"
    print(f"KERS on {result.cycle!r}: variator {result.variator}, vehicle {result.vehicle}, "
          f"strategy {summary['strategy']}")
    print(f"  KERS boost (eq. 17)             {100 * result.kers_boost:8.2f} %")
    print(f"  round-trip efficiency (eq. 18)  {rt:>10}")
    print(f"  final multiplier ratio          {result.final_multiplier_ratio:8.3f}  "
          f"({'optimised' if optimised else 'given'})")
    print(f"  energy audit relative error     {result.energy_audit_relative_error:10.2e}")
    print()
    width = max(len(k) for k in result.energies.as_dict())
    print(f"{'energy (propshaft)'.ljust(width)}  {'kJ':>10}")
    for name, value in result.energies.as_dict().items():
        print(f"{name.ljust(width)}  {value / 1e3:10.2f}")


def run(args, setup, cycle, kers) -> int:
    """``toroidal kers`` for a strategy other than plain greedy."""
    from toroidal.errors import InputError, check_positive
    from toroidal.kers.dp import CONTROL_NODES, STATE_NODES, solve_dp
    from toroidal.kers.final_multiplier import optimise_final_multiplier
    from toroidal.kers.simulate import KersProblem
    from toroidal.kers.strategies_dp import CAUSAL_STRATEGIES

    if args.strategy != "dp" and (args.dp_state_nodes is not None or args.dp_control_nodes is not None):
        raise InputError("--dp-state-nodes/--dp-control-nodes", "given", "only with --strategy dp")
    base = "greedy" if args.strategy == "dp" else args.strategy
    problem = KersProblem(setup.vehicle, kers, cycle, strategy=CAUSAL_STRATEGIES[base]())
    if args.final_multiplier_ratio is not None:
        ratio = float(check_positive("--final-multiplier-ratio", args.final_multiplier_ratio))
        result, optimised = problem.run(ratio), False
    elif setup.final_multiplier_ratio_fixed:
        result, optimised = problem.run(), False
    else:
        result, optimised = optimise_final_multiplier(problem).result, True
    if args.strategy != "dp":
        summary = result.summary()
        summary.update(strategy=args.strategy, strategy_description=result.strategy,
                       final_multiplier_optimised=optimised)
        if args.json:
            _print_json(summary)
        else:
            _print_text(result, summary, optimised)
        return 0

    state_nodes = STATE_NODES if args.dp_state_nodes is None else args.dp_state_nodes
    control_nodes = CONTROL_NODES if args.dp_control_nodes is None else args.dp_control_nodes
    if state_nodes < 3:
        raise InputError("--dp-state-nodes", state_nodes, "an integer >= 3")
    if control_nodes < 2:
        raise InputError("--dp-control-nodes", control_nodes, "an integer >= 2")
    dp = solve_dp(
        problem, result.final_multiplier_ratio, state_nodes=state_nodes, control_nodes=control_nodes,
        initial_speed=result.initial_flywheel_speed,
    )
    summary = dp.replay.summary()
    summary.update(
        strategy="dp",
        strategy_description="deterministic dynamic programming, charge-sustaining (docs/dp.md)",
        kers_boost=dp.bound,
        final_multiplier_optimised=optimised,
        dp_state_nodes=dp.state_nodes,
        dp_control_nodes=dp.control_nodes,
        dp_tolerance=dp.tolerance,
        dp_valid=dp.valid,
        dp_reason=dp.reason,
        charge_sustaining_band_rad_s=dp.band,
        replayed_kers_boost=dp.replayed_kers_boost,
        greedy_kers_boost=result.kers_boost,
    )
    if args.json:
        _print_json(summary)
        return 0
    _print_text(dp.replay, summary, optimised)
    print()
    print(f"  DP optimum (bound, {dp.state_nodes} x {dp.control_nodes} nodes)  {100 * dp.bound:8.2f} %"
          f"  (grid tolerance {100 * dp.tolerance:.2f} points)")
    print(f"  DP replayed through the simulator      {100 * dp.replayed_kers_boost:8.2f} %")
    print(f"  greedy, same final multiplier ratio    {100 * result.kers_boost:8.2f} %")
    if not dp.valid:
        print(f"  DP NOT valid: {dp.reason}")
    return 0
