"""The paper's x/y figure: x(t) and y(t) against their references, for the
reference study's poles and the paper's (§3.3), from the Python package.

    python examples/python/paper_xy.py [OUT.png]      # default target/paper_xy.png

Needs matplotlib (``pip install matplotlib``); without it, says so and stops
(exit 0), so a test run without it is not a failure.
"""

from __future__ import annotations

import os
import sys

import sosmc


def main(argv: list[str]) -> int:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("paper_xy.py: matplotlib is not installed (pip install matplotlib): skipped, no figure drawn")
        return 0
    out = argv[1] if len(argv) > 1 else os.path.join("target", "paper_xy.png")
    runs = {}
    for name in ["reference", "s33"]:
        sc = sosmc.paper()
        sc["controller"]["placement"]["x_theta"] = sosmc.preset(name)
        sc["controller"]["placement"]["y_phi"] = None  # y–φ linked to x–θ, as --preset does
        runs[name] = sosmc.run(sc)
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    first = runs["reference"]
    for ax, axis in zip(axes, ["x", "y"]):
        ax.plot(first.t, first.column(f"{axis}_ref"), "k--", lw=1, label=f"{axis} reference")
        for name, r in runs.items():
            label = f"{axis}, {name} (RMSE {r.metrics['rmse'][axis]:.4f} m)"
            ax.plot(r.t, r.column(axis), lw=1.2, label=label)
        ax.set_ylabel(f"{axis} (m)")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="lower right", fontsize=8)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Tracking of x and y: reference study's poles vs the paper's (s33)")
    fig.tight_layout()
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    fig.savefig(out, dpi=120)
    print(f"paper_xy.py: wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
