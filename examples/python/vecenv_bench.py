"""Throughput of the Python-law paths: sosmc.VecEnv in quad-steps per second, and
sosmc.run(controller=...) against the Rust law's run.

    python examples/python/vecenv_bench.py [--n 1024] [--steps 2000] [--rounds 5] [--runs 5] [--threads 1]

Build the wheel with the release profile first (``scripts/test-python --profile
release``). Per round, alternating so that a load change on a shared machine
hits both sides:

- VecEnv: n vehicles on the paper's scenario, ``--steps`` steps of a trivial
  numpy law (hover thrust plus a proportional-derivative term on z, a few
  vectorised numpy operations), timed over the steps alone; quad-steps/s =
  n · steps / wall time (one vehicle advanced one plant step).
- run: ``sosmc.run`` of the paper's scenario (50 s, 50,001 law calls) with a
  trivial Python law object (``update`` returning a hover thrust with a z
  term), against ``sosmc.run`` with the Rust law.

Prints the median (and min) over the rounds.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import sosmc


class PdZ:
    """Hover thrust plus a PD term on z: the cheapest law that still flies."""

    def __init__(self, m: float, g: float) -> None:
        self.mg = m * g

    def update(self, t, state, reference):
        return (self.mg + 2.0 * (reference[2] - state[10]) - 1.5 * state[11], 0.0, 0.0, 0.0)


def vecenv_round(n: int, steps: int, threads: int = 1) -> float:
    sc = sosmc.paper()
    env = sosmc.VecEnv(n, sc, threads=threads)
    p = sc["plant"]
    mg = p["m"] * p["g"]
    obs, info = env.reset()
    u = np.zeros((n, 4))
    t0 = time.perf_counter()
    for _ in range(steps):
        u[:, 0] = mg + 2.0 * (info["reference"][:, 2] - obs[:, 10]) - 1.5 * obs[:, 11]
        obs, _, _, _, info = env.step(u)
    wall = time.perf_counter() - t0
    return n * steps / wall


def run_round(runs: int) -> tuple[float, float]:
    sc = sosmc.paper()
    p = sc["plant"]
    py_ts, rust_ts = [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        r = sosmc.run(sc, controller=PdZ(p["m"], p["g"]))
        py_ts.append(time.perf_counter() - t0)
        assert r.steps == 50_000, r
        t0 = time.perf_counter()
        sosmc.run(sc)
        rust_ts.append(time.perf_counter() - t0)
    return statistics.median(py_ts), statistics.median(rust_ts)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=1024)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--runs", type=int, default=5, help="runs of each law per round")
    ap.add_argument("--threads", type=int, default=1, help="VecEnv's threads (0: every core)")
    args = ap.parse_args()

    vecenv_round(args.n, 50)  # warm-up
    run_round(1)
    rates, py_s, rust_s, ratios = [], [], [], []
    for _ in range(args.rounds):
        rates.append(vecenv_round(args.n, args.steps, args.threads))
        p, r = run_round(args.runs)
        py_s.append(p)
        rust_s.append(r)
        ratios.append(p / r)
    med = statistics.median
    print(f"VecEnv, n = {args.n}, threads = {args.threads}, trivial numpy law, {args.steps} steps a round, "
          f"{args.rounds} rounds:")
    print(f"  {med(rates):.3g} quad-steps/s median ({min(rates):.3g} min, {max(rates):.3g} max)")
    print(f"  {med(rates) / args.n:.3g} env steps/s; goal 1e6 quad-steps/s: {'met' if med(rates) >= 1e6 else 'NOT met'}")
    print(f"sosmc.run of the paper's scenario (50,000 steps), median of {args.runs} runs a round:")
    print(f"  Python law {med(py_s) * 1e3:.1f} ms, Rust law {med(rust_s) * 1e3:.2f} ms")
    print(f"  ratio {med(ratios):.1f}x median ({min(ratios):.1f}-{max(ratios):.1f}); "
          f"goal within 20x: {'met' if med(ratios) <= 20 else 'NOT met'}")


if __name__ == "__main__":
    main()
