"""The paper's SOSMC written in numpy, flown on many vehicles through sosmc.VecEnv,
against the Rust law's own runs.

    python examples/python/vecenv_sosmc.py [--n 1024] [--duration 50] [--sigma 0.001]

Every vehicle flies the paper's scenario with measurement noise (σ on the
angles and the positions), vehicle i drawing from seed 1 + i. The numpy law is
the lab's (crates/sosmc/src/control/sosmc.rs, the paper's configuration: world
frame, the guarded u1 schedule, no drag-aware placement), vectorised over the
vehicles; its per-vehicle RMSE of x, y, z, ψ (over every step, as the lab's
metrics) is compared with ``sosmc.batch`` of the same scenarios under the Rust
law. numpy's sin/cos may differ from the core's libm in the last bit, so the
trajectories agree to rounding, not bit for bit: the script asserts the RMSEs
agree to a relative 1e-6 and prints the largest difference.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import sosmc

COS_GUARD = 0.1
THRUST_GUARD = 0.1


class NumpySosmc:
    """The SOSMC of the paper (eqs. 8–17 as the lab reads them), for (n, 12) states."""

    def __init__(self, scenario: dict, cubic_x: dict, cubic_y: dict) -> None:
        p = scenario["plant"]
        g = scenario["controller"]["gains"]
        # The law's own model (controller.model), as the lab's law uses it.
        mp = scenario["controller"].get("model", p)
        self.m, self.l, self.g = mp["m"], mp["l"], mp["g"]
        jx, jy, jz = mp["jx"], mp["jy"], mp["jz"]
        k1, k2, k3, k4, k5, k6 = mp["drag"]
        wr = mp.get("omega_r_jr", 0.0)
        self.a = {
            1: (jy - jz) / jx, 2: wr / jx, 3: -k1 * self.l / jx,
            4: (jz - jx) / jy, 5: -wr / jy, 6: -k2 * self.l / jy,
            7: (jx - jy) / jz, 8: -k3 * self.l / jz,
            9: -k4 / self.m, 10: -k5 / self.m, 11: -k6 / self.m,
        }
        self.jx_l, self.jy_l, self.jz = jx / self.l, jy / self.l, jz
        self.cz, self.cpsi = g["cz"], g["cpsi"]
        self.eps, self.nn, self.phi_bl = g["eps"], g["n"], g["boundary_layer"]
        # c1 = p1/gx, c2 = p0/gx, c3 = 1, c4 = p2 (x–θ); c5…c8 likewise (y–φ).
        self.px = (cubic_x["p2"], cubic_x["p1"], cubic_x["p0"])
        self.py = (cubic_y["p2"], cubic_y["p1"], cubic_y["p0"])

    def sat(self, s: np.ndarray) -> np.ndarray:
        if self.phi_bl > 0:
            return np.clip(s / self.phi_bl, -1.0, 1.0)
        return np.sign(s)

    @staticmethod
    def guard(c: np.ndarray) -> np.ndarray:
        m = np.maximum(np.abs(c), COS_GUARD)
        return np.where(c >= 0, m, -m)

    def update(self, x: np.ndarray, ref: np.ndarray) -> np.ndarray:
        a, m, gr = self.a, self.m, self.g
        phi, dphi, theta, dtheta, psi, dpsi, px, dx, py, dy, pz, dz = x.T
        rp, rv, ra = ref[:, 0:4], ref[:, 4:8], ref[:, 8:12]
        sphi, cphi = np.sin(phi), np.cos(phi)
        sth, cth = np.sin(theta), np.cos(theta)
        spsi, cpsi = np.sin(psi), np.cos(psi)
        # z: u1 = m (g + z̈_d + cz ė_z − a11 ż + ε1 sat(s1) + n1 s1) / max(cφcθ, 0.1)
        ez, dez = rp[:, 2] - pz, rv[:, 2] - dz
        s1 = self.cz * ez + dez
        n1 = gr + ra[:, 2] + self.cz * dez - a[11] * dz + self.eps[0] * self.sat(s1) + self.nn[0] * s1
        u1 = m * n1 / np.maximum(cphi * cth, COS_GUARD)
        # ψ
        epsi, depsi = rp[:, 3] - psi, rv[:, 3] - dpsi
        s2 = self.cpsi * epsi + depsi
        u4 = self.jz * (ra[:, 3] + self.cpsi * depsi - a[7] * dphi * dtheta - a[8] * dpsi
                        + self.eps[1] * self.sat(s2) + self.nn[1] * s2)
        # The input gains of the under-actuated channels, with the guarded thrust.
        u1s = np.maximum(u1, THRUST_GUARD * m * gr)
        gcpsi = self.guard(cpsi)
        gx = u1s * self.guard(cphi) * gcpsi / m
        gy = -u1s * gcpsi / m
        p2x, p1x, p0x = self.px
        p2y, p1y, p0y = self.py
        c1, c2, c4 = p1x / gx, p0x / gx, p2x
        c5, c6, c8 = p1y / gy, p0y / gy, p2y
        # The model's ẍ, ÿ (eq. 6, no disturbance) at the unguarded u1.
        xdd = a[9] * dx + u1 / m * (cphi * sth * cpsi + sphi * spsi)
        ydd = a[10] * dy + u1 / m * (cphi * sth * spsi - sphi * cpsi)
        ex, dex, eax = rp[:, 0] - px, rv[:, 0] - dx, ra[:, 0] - xdd
        ey, dey, eay = rp[:, 1] - py, rv[:, 1] - dy, ra[:, 1] - ydd
        s3 = c1 * dex + c2 * ex - dtheta - c4 * theta
        u3 = self.jy_l * (c1 * eax + c2 * dex - c4 * dtheta + self.eps[2] * self.sat(s3) + self.nn[2] * s3
                          - a[4] * dphi * dpsi - a[5] * dphi - a[6] * dtheta)
        s4 = c5 * dey + c6 * ey - dphi - c8 * phi
        u2 = self.jx_l * (c5 * eay + c6 * dey - c8 * dphi + self.eps[3] * self.sat(s4) + self.nn[3] * s4
                          - a[1] * dtheta * dpsi - a[2] * dtheta - a[3] * dphi)
        return np.stack([u1, u2, u3, u4], axis=1)


AXES = ["x", "y", "z", "psi"]
AXIS_STATE = [6, 8, 10, 4]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=1024)
    ap.add_argument("--duration", type=float, default=50.0)
    ap.add_argument("--sigma", type=float, default=0.001, help="noise σ on angles (rad) and positions (m)")
    ap.add_argument("--rtol", type=float, default=1e-6)
    args = ap.parse_args()

    sc = sosmc.paper()
    sc["duration"] = args.duration
    sc["noise"].update(seed=1, sigma_angle=args.sigma, sigma_position=args.sigma)
    design = sosmc.run(dict(sc, duration=0.01)).design
    law = NumpySosmc(sc, design[0]["cubic"], design[1]["cubic"])

    env = sosmc.VecEnv(args.n, sc)
    t0 = time.perf_counter()
    obs, info = env.reset()
    sq = np.zeros((args.n, 4))
    count = np.zeros(args.n)
    done = np.zeros(args.n, dtype=bool)

    def accumulate(ref: np.ndarray) -> None:
        e = ref[:, 0:4] - env.states()[:, AXIS_STATE]
        live = ~done
        sq[live] += e[live] ** 2
        count[live] += 1

    accumulate(info["reference"])
    while True:
        obs, _, term, trunc, info = env.step(law.update(obs, info["reference"]))
        done |= term
        accumulate(info["reference"])
        done |= trunc
        if done.all():
            break
    wall = time.perf_counter() - t0
    rmse = np.sqrt(sq / np.maximum(count, 1)[:, None])

    t1 = time.perf_counter()
    study = sosmc.batch(patches=[{"noise": {"seed": 1 + i}} for i in range(args.n)], base=sc)
    rust_wall = time.perf_counter() - t1
    rows = study.rows
    rust = np.array([[float(r[f"rmse.{a}"]) for a in AXES] for r in rows])
    diverged_np = sum(s["status"] == "diverged" for s in env.statuses())
    rel = np.abs(rmse - rust) / np.maximum(np.abs(rust), 1e-12)
    steps = env.steps
    print(f"{args.n} vehicles × {steps} steps ({args.duration:g} s), noise σ = {args.sigma:g}")
    print(f"numpy SOSMC through VecEnv: {wall:.2f} s wall, {args.n * steps / wall:.3g} quad-steps/s")
    print(f"Rust law, sosmc.batch on all cores: {rust_wall:.2f} s wall")
    print(f"diverged: numpy {diverged_np}, Rust {sum(1 for r in rows if r.get('status') == 'diverged')}")
    for j, a in enumerate(AXES):
        print(f"  rmse.{a:<4} mean {rmse[:, j].mean():.6g} (Rust {rust[:, j].mean():.6g}), "
              f"largest relative difference {rel[:, j].max():.2e}")
    worst = float(rel.max())
    assert worst <= args.rtol, f"the numpy law's RMSE differs from the Rust law's by {worst:.2e} > {args.rtol:g}"
    print(f"OK: every vehicle's RMSE within a relative {args.rtol:g} of the Rust law's (largest {worst:.2e})")


if __name__ == "__main__":
    main()
