"""The default step against a run at a quarter of it (issue 13): N_MV and a_zp95 at the three floor points of the
303-s comfort test (passive, 250 km/h), and the step railsim chooses (railsim.sim.step.default_step).

    PYTHONPATH=. python benchmarks/step_convergence.py        # writes benchmarks/step_convergence_results.md
"""

from __future__ import annotations

import datetime
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
SPEED = 250 / 3.6  # m/s


def comfort(dt):
    from railsim.model import load_vehicle
    from railsim.paths import DEFAULT_VEHICLE, SCENARIO_TRACKS
    from railsim.scenarios import default_duration, evaluate
    from railsim.sim.simulation import Scenario, Simulation
    from railsim.track import load_track

    vehicle, track = load_vehicle(DEFAULT_VEHICLE), load_track(SCENARIO_TRACKS["comfort"])
    sc = Scenario(speed=SPEED, duration=default_duration("comfort", track, vehicle, SPEED), dt=dt, seed=track.seed, name="comfort")
    sim = Simulation(vehicle, track, sc)
    t = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        result = sim.run(Path(tmp) / "run")
        wall = time.perf_counter() - t
        summary = evaluate("comfort", result, vehicle=vehicle, track=track)
    return sim, summary["points"], wall


def main():
    from railsim.sim import step
    from railsim.sim.benchmark import machine
    from railsim.sim.static import settle

    import os

    load0 = " / ".join(f"{v:.1f}" for v in os.getloadavg())
    sim, points, wall = comfort(None)
    dt = sim.scenario.dt
    x0, pre = settle(sim.eq, SPEED)
    lam = step.largest_eigenvalue(sim.eq, x0, pre, SPEED)
    _, fine, wall_fine = comfort(dt / 4)
    load1 = " / ".join(f"{v:.1f}" for v in os.getloadavg())
    lines = [
        "# Step convergence of the comfort test",
        "",
        f"{datetime.date.today()}, {machine()}; `PYTHONPATH=. python benchmarks/step_convergence.py`.",
        f"Load average (1/5/15 min) before / after: {load0}; {load1} (the machine shared with other sessions).",
        "",
        f"Passive coach (models/v250_coach.toml), 250 km/h, {sim.scenario.duration:g} s (run-in + 300 s), the comfort",
        f"track's seed.  Largest |lambda| of the linearisation at the settled state: {lam:.0f} 1/s; RK4's limit",
        f"|lambda| dt < {step.RK4_LIMIT} with the flange-contact margin {step.FLANGE_MARGIN} gives dt <= "
        f"{step.RK4_LIMIT / (step.FLANGE_MARGIN * lam) * 1e3:.3f} ms, rounded down to a whole fraction of the 5-ms output",
        f"interval: the default step **{dt * 1e3:g} ms** ({lam * dt:.2f} = |lambda| dt on the tread).",
        "",
        f"| point | N_MV at {dt * 1e3:g} ms | N_MV at {dt / 4 * 1e3:g} ms | difference | a_zp95 at {dt * 1e3:g} ms (m/s^2) "
        f"| a_zp95 at {dt / 4 * 1e3:g} ms | difference |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name in points:
        a, b = points[name], fine[name]
        rel_n = (a["n_mv"] - b["n_mv"]) / b["n_mv"]
        rel_a = (a["a_zp95"] - b["a_zp95"]) / b["a_zp95"]
        lines.append(f"| {name} | {a['n_mv']:.6f} | {b['n_mv']:.6f} | {rel_n * 100:+.2e} % | {a['a_zp95']:.6f} | "
                     f"{b['a_zp95']:.6f} | {rel_a * 100:+.2e} % |")
    lines += ["", f"Wall time of the runs (warm cache, shared machine): {wall:.0f} s at {dt * 1e3:g} ms, "
              f"{wall_fine:.0f} s at {dt / 4 * 1e3:g} ms (the first includes its compilation if the cache was cold).",
              "Criterion (issue 13): within 0.1 %.",
              "",
              "Not met, and no step meets it: the indices move with the step without converging.  On the default coach",
              "(swing-arm pivots at axle height) the leading wheelset still reaches 12.4-12.6 mm on this straight track",
              "(flange contact) at every step, and runs at different steps part ways within seconds: against a run at",
              "0.15625 ms, a channel's difference first passes 1 % of its r.m.s. after 2.5-4 s at 1.25 ms, 3.5-6.5 s at",
              "0.625 ms and 7-16 s at 0.3125 ms, and over the 303 s the r.m.s. of the difference is, at every step,",
              "0.03-0.06 of the channel's own r.m.s. for the floor's vertical accelerations, 0.2-0.35 for the lateral ones",
              "and 0.3-0.8 for the carbody's and wheelsets' lateral motions (benchmarks/step_convergence_detail.py, .json;",
              "the same 1.25 ms with the equations' rounding changed by the masses-as-inputs build, ~1e-16 relative in the",
              "right-hand side, moves point 1's N_MV by 1.3 %).  N_MV and a_zp95 are then statistics of",
              "different samples of the same motion: at point 2, N_MV is 0.6927, 0.7012, 0.6898 and 0.7003 at 1.25,",
              "0.625, 0.3125 and 0.15625 ms, a +-0.8 % scatter with no trend in the step (0.3125 against 0.15625 ms:",
              "-1.5 %, larger than 1.25 against 0.3125 ms).  A smaller default step would cost its factor in run time",
              "(48 / 73 / 110 / 184 s wall for the four steps in that benchmark's run, each with its ~25 s compilation)",
              "and buy no convergence; the",
              "criterion is reachable only for a coach whose wheelsets stay off their flanges on this track (the earlier",
              "coach converged to < 1 ppm at 1 ms), or with indices averaged over seeds."]
    (HERE / "step_convergence_results.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
