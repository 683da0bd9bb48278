"""``toroidal fuel``: fuel and CO2 of the city car with and without the KERS (thin: parse, call, print).

Top-level imports are stdlib only; the physics is imported inside the handler.
"""

from __future__ import annotations

import argparse

__all__ = ["register"]

_VARIANT_LABELS = {
    "conventional": "conventional",
    "stop_start": "stop-start",
    "kers": "KERS",
    "kers_stop_start": "KERS + stop-start",
}


def _run_fuel(args) -> int:
    from toroidal.cycles import load_cycle
    from toroidal.driveline.cvt import variator_efficiency
    from toroidal.errors import check_positive
    from toroidal.fuel.compare import compare_variants, default_fuel_setup
    from toroidal.fuel.engine_file import load_engine
    from toroidal.fuel.setup_file import load_fuel_setup

    engine = load_engine(args.engine) if args.engine else None
    if args.vehicle:
        setup = load_fuel_setup(args.vehicle, engine=engine)
    else:
        setup = default_fuel_setup()
        if engine is not None:
            import dataclasses

            from toroidal.fuel.gearbox import DirectDrive, StepGearbox

            # a power-fraction engine runs through a FASTSim-like direct drive
            setup = dataclasses.replace(setup, engine=engine,
                                        transmission=StepGearbox() if engine.speed_dependent else DirectDrive())
    cycle = load_cycle(args.cycle)
    ratio = None
    if args.final_multiplier_ratio is not None:
        ratio = float(check_positive("--final-multiplier-ratio", args.final_multiplier_ratio))
    comparison = compare_variants(setup, cycle, variator_efficiency(args.variator), final_multiplier_ratio=ratio)
    if args.json:
        from toroidal.jsonable import dumps

        print(dumps(comparison.to_dict(), indent=2))
        return 0
    k = comparison.kers
    print(f"Fuel on {cycle.name!r} ({comparison.distance / 1e3:.3f} km): engine {setup.engine.name} "
          f"({comparison.engine['form']}), {comparison.variants['conventional'].fuel.name}; KERS variator {comparison.variator}")
    print(f"  vehicle {k['vehicle_mass_without_kers_kg']:g} kg without KERS, {k['vehicle_mass_with_kers_kg']:g} kg with "
          f"the {comparison.kers_mass:g} kg KERS; KERS boost {100 * k['kers_boost']:.2f} %, "
          f"tau_FM {k['final_multiplier_ratio']:.2f} ({'optimised' if k['final_multiplier_optimised'] else 'given'})")
    headers = ["variant", "L/100 km", "CO2 g/km", "fuel g", "saving", "engine out kJ", "idle fuel kJ", "audit"]
    rows = []
    for name, r in comparison.variants.items():
        rows.append([_VARIANT_LABELS[name], f"{r.fuel_l_per_100km:.3f}", f"{r.co2_g_per_km:.1f}", f"{r.fuel_mass * 1e3:.1f}",
                     f"{100 * comparison.saving(name):.1f} %", f"{r.engine_output_energy / 1e3:.0f}",
                     f"{r.idle_fuel_energy / 1e3:.0f}", f"{r.energy_audit_relative_error:.0e}"])
    cells = [headers] + rows
    widths = [max(len(row[i]) for row in cells) for i in range(len(headers))]
    for j, row in enumerate(cells):
        print("  " + "  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(row, widths))))
        if j == 0:
            print("  " + "  ".join("-" * w for w in widths))
    for name, r in comparison.variants.items():
        if not r.valid:
            print(f"  NOT VALID {name}: {r.reason}")
    print("  hot start; conventional car idles at standstill and while braking; stop-start: engine off at standstill "
          "and while the KERS alone drives, fuel cut off while braking")
    return 0


def register(subparsers) -> None:
    """Add the ``fuel`` subcommand."""
    p = subparsers.add_parser(
        "fuel",
        help="fuel and CO2 of the city car: conventional, stop-start, KERS, KERS + stop-start",
        description=(
            "Fuel (L/100 km, kg), CO2 (g/km) and the saving against the conventional car of four variants on a drive "
            "cycle: conventional; stop-start; with the flywheel KERS; KERS + stop-start. Engine map, five-speed "
            "gearbox with launch clutch, idle and fuel cut-off; the KERS (its 25 kg included) from 'toroidal kers'. "
            "Model and sources: docs/fuel.md."
        ),
        epilog=(
            "examples:\n"
            "  toroidal fuel --cycle ftp75\n"
            "  toroidal fuel --cycle nedc --variator shtv --engine examples/engine_willans.toml --json"
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--cycle", required=True, help="a shipped cycle (see 'toroidal cycles') or a CSV file ending in .csv")
    p.add_argument("--variator", default="dftv", help="KERS variator preset: shtv, sftv or dftv (default dftv)")
    p.add_argument("--vehicle", help="vehicle TOML file (examples/city_car.toml layout, plus optional [kers] and "
                                     "[gearbox] tables); the article's city car by default")
    p.add_argument("--engine", help="engine file, TOML (examples/engine_*.toml) or CSV map; the shipped 1.2 L map by default")
    p.add_argument("--final-multiplier-ratio", type=float, default=None,
                   help="fixed final multiplier ratio tau_FM; optimised for the KERS boost when omitted")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_run_fuel)
