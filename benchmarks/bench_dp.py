"""Speed and grid convergence of the KERS dynamic programming (``docs/dp.md``); prints, no assertions.

    python benchmarks/bench_dp.py [--quick]

1. FTP-75 (1874 steps), DFTV, at the final multiplier ratio optimal for greedy: one DP at 200
   state nodes and the default 41 control nodes (backward recursion + forward pass + replay
   through the simulator), after a warm-up call that loads or compiles the numba kernels
   (reported apart: "cold cache excluded"); the greedy periodic simulation as a baseline in
   the same process;
2. scaling and convergence with the state nodes (50 -> 800, 41 controls) and the control nodes
   (11 -> 161, 200 states): time, DP bound, replayed boost, their difference and the grid
   tolerance;
3. the DP on the DFTV efficiency map (proportional clamping law, default 31 x 24 x 8 grid, the
   flywheel drag model on, as ``toroidal kers --law proportional --strategy dp``), at 200 x 41
   nodes (100 x 11 with ``--quick``) and the same tau_FM, against the DP on the article's curve
   at the same nodes in the same process.
"""

from __future__ import annotations

import sys
import time

from benchtools import median_run

from toroidal.cycles import get_cycle
from toroidal.driveline import CITY_CAR, KersUnit, variator_efficiency
from toroidal.driveline.vehicle_file import default_setup
from toroidal.kers import KersProblem
from toroidal.kers.chain import variator_model
from toroidal.kers.dp import CONTROL_NODES, solve_dp
from toroidal.kers.final_multiplier import optimise_final_multiplier
from toroidal.variator.clamping import ProportionalClamping


def main(quick: bool = False) -> None:
    cycle = get_cycle("ftp75")
    problem = KersProblem(CITY_CAR, KersUnit(variator_efficiency("dftv")), cycle)
    optimum = optimise_final_multiplier(problem)
    tfm, w0 = optimum.ratio, optimum.result.initial_flywheel_speed
    print(f"FTP-75 ({problem.road_load.time_step.size} steps), DFTV, tau_FM = {tfm:.3f} (greedy optimum), "
          f"start {w0:.1f} rad/s; greedy boost {100 * optimum.kers_boost:.3f} %")

    t0 = time.perf_counter()
    solve_dp(problem, tfm, state_nodes=20, control_nodes=3, initial_speed=w0)
    print(f"warm-up (load or compile the DP kernels):      {time.perf_counter() - t0:8.2f} s")

    t_greedy, _ = median_run(lambda: problem.run(tfm), 5)
    t_dp, dp = median_run(lambda: solve_dp(problem, tfm, state_nodes=200, initial_speed=w0), 3)
    print(f"greedy periodic simulation (baseline):          {1e3 * t_greedy:8.2f} ms")
    print(f"DP, 200 state x {CONTROL_NODES} control nodes (median of 3): {t_dp:8.2f} s "
          f"({t_dp / t_greedy:.0f} x greedy); target < 2 s")
    print(f"   bound {100 * dp.bound:.3f} %, replayed {100 * dp.replayed_kers_boost:.3f} %, valid {dp.valid}")

    states = (50, 100, 200) if quick else (50, 100, 200, 400, 800)
    controls = (11, 21, 41) if quick else (11, 21, 41, 81, 161)
    print()
    print("state nodes  control nodes   time s   bound %  replayed %  replayed-bound pp  tolerance pp  valid")
    grid = [(n, CONTROL_NODES) for n in states] + [(200, m) for m in controls if m != CONTROL_NODES]
    for n, m in grid:
        t0 = time.perf_counter()
        r = solve_dp(problem, tfm, state_nodes=n, control_nodes=m, initial_speed=w0)
        dt = time.perf_counter() - t0
        print(f"{n:11d}  {m:13d}  {dt:7.2f}  {100 * r.bound:8.3f}  {100 * r.replayed_kers_boost:10.3f}  "
              f"{100 * (r.replayed_kers_boost - r.bound):17.3f}  {100 * r.tolerance:12.3f}  {r.valid}")

    n, m = (100, 11) if quick else (200, CONTROL_NODES)
    setup = default_setup().with_law(ProportionalClamping())
    emap = variator_model("dftv", ProportionalClamping())  # disk-cached map
    on_map = KersProblem(setup.vehicle, setup.kers_unit(emap), cycle)
    greedy = on_map.run(tfm)
    solve_dp(on_map, tfm, state_nodes=20, control_nodes=3)  # warm-up (the same kernels, new types)
    t_curve, _ = median_run(lambda: solve_dp(problem, tfm, state_nodes=n, control_nodes=m, initial_speed=w0), 1)
    t_map, r = median_run(lambda: solve_dp(on_map, tfm, state_nodes=n, control_nodes=m), 1)
    print()
    print(f"on the efficiency map ({'x'.join(map(str, emap.shape))}, proportional law, drag on), "
          f"{n} x {m} nodes, tau_FM = {tfm:.3f}:")
    print(f"   DP on the map {t_map:8.2f} s, on the article's curve {t_curve:8.2f} s ({t_map / t_curve:.1f} x)")
    print(f"   greedy {100 * greedy.kers_boost:.3f} %, DP bound {100 * r.bound:.3f} %, replayed "
          f"{100 * r.replayed_kers_boost:.3f} %, tolerance {100 * r.tolerance:.3f} pp, valid {r.valid}")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv[1:])
