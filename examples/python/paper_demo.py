"""The paper's closed-loop scenario through fmpy, for AFTC, PID and AFFTC: prints the RMSE and
bound table beside the paper's Table 2 and writes the plots of the paper's Figs. 2-5.

    python examples/python/paper_demo.py --out results --docs-img docs/img   (`make figures`,
                                                                    which `make demo` runs)
"""

import argparse
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from crf_master import closed_loop, rmse  # noqa: E402

PAPER_TABLE_2 = {"pid": (0.0216, 0.0273), "afftc": (0.0183, 0.0172), "aftc": (0.0102, 0.0118)}
LABELS = {"aftc": "AFTC", "pid": "PID", "afftc": "AFFTC"}
COLORS = {"aftc": "tab:blue", "pid": "tab:orange", "afftc": "tab:green"}


def summary(run):
    outside = run["bound_ok"] < 0.5
    first = run["time"][np.argmax(outside)] if outside.any() else None
    return {
        "rmse": (rmse(run["e1_1"]), rmse(run["e1_2"])),
        "outside": int(outside.sum()),
        "first_exit": first,
        "max_mu": (float(run["mu1"].max()), float(run["mu2"].max())),
        "peak_u": (float(np.abs(run["u_F1"]).max()), float(np.abs(run["u_F2"]).max())),
        "samples": len(run["time"]),
    }


def table(results):
    lines = [
        "| controller | RMSE θ (rad) | RMSE φ (rad) | samples outside (k_b, k_c) | first exit (s) | paper Table 2 θ / φ |",
        "|---|---|---|---|---|---|",
    ]
    for name, s in results.items():
        exit_ = "never" if s["first_exit"] is None else f"{s['first_exit']:.3f}"
        paper = PAPER_TABLE_2[name]
        lines.append(
            f"| {LABELS[name]} | {s['rmse'][0]:.3g} | {s['rmse'][1]:.3g} | {s['outside']} of "
            f"{s['samples']} | {exit_} | {paper[0]} / {paper[1]} |"
        )
    return "\n".join(lines)


def plots(runs, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = runs["aftc"]["time"]
    a = runs["aftc"]

    def figure(filename, title, draw, height=7):
        """One panel per joint (θ, then φ); draw(ax, joint, index) fills a panel."""
        fig, axes = plt.subplots(2, 1, figsize=(9, height), sharex=True)
        for ax, (joint, i) in zip(axes, [("θ", "1"), ("φ", "2")]):
            draw(ax, joint, i)
            ax.legend(loc="upper right", fontsize=8)
        axes[0].set_title(title)
        axes[-1].set_xlabel("time (s)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, filename), dpi=120)
        plt.close(fig)

    def errors(ax, joint, i):  # Fig. 2: tracking errors with the prescribed bounds
        for name, run in runs.items():
            ax.plot(run["time"], run["e1_" + i], color=COLORS[name], lw=1, label=LABELS[name])
        ax.plot(t, a["k_b" + i], "k--", lw=1, label="k_b(t), k_c(t)")
        ax.plot(t, a["k_c" + i], "k--", lw=1)
        lim = 3 * max(abs(a["k_b" + i][-1]), a["k_c" + i][-1])
        ax.set_ylim(-lim, lim)
        ax.axvline(10, color="grey", lw=0.5)
        ax.set_ylabel(f"e1 of {joint} (rad)")

    def forces(ax, joint, i):  # Fig. 3: driving forces
        for name, run in runs.items():
            ax.plot(run["time"], run["u_F" + i], color=COLORS[name], lw=1, label=LABELS[name])
        ax.set_ylim(-30, 30)
        ax.set_ylabel(f"u_F{i} ({joint}) (N)")

    def estimate(ax, joint, truth, truth_label, est, est_label, err_label):
        ax.plot(t, truth, color="grey", lw=1, label=truth_label)
        ax.plot(t, est, color="tab:blue", lw=1, label=est_label)
        ax.plot(t, est - truth, color="tab:red", lw=1, label=err_label)
        ax.set_ylabel(f"{joint} (N)")

    def fat(ax, joint, i):  # Fig. 4: FAT approximation error ε_Z = Δξ − Ŵᵀφ (25)
        estimate(ax, joint, a["xi" + i], "Δξ (true, from the plant)", a["fat" + i], "Ŵᵀφ",
                 "Ŵᵀφ − Δξ = −ε_Z")

    def observer(ax, joint, i):  # Fig. 5: δ̃ = δ̂ − δ with δ = d + ε_Z (27)
        delta = a["d" + i] + a["xi" + i] - a["fat" + i]
        estimate(ax, joint, delta, "δ = d + ε_Z", a["delta_hat" + i], "δ̂", "δ̃ = δ̂ − δ")

    figure("fig2_tracking_errors.png",
           "Fig. 2: tracking errors (faults from t = 10 s); y range clipped to the bounds", errors)
    figure("fig3_driving_forces.png",
           "Fig. 3: commanded driving forces (AFFTC saturates; y range clipped)", forces)
    figure("fig4_fat_error.png", "Fig. 4: FAT approximation error of AFTC", fat, height=6)
    figure("fig5_observer_error.png", "Fig. 5: disturbance-observer error of AFTC", observer,
           height=6)


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--fmu-dir", default="fmu")
    p.add_argument("--out", default="results")
    p.add_argument("--t-end", type=float, default=60.0)
    p.add_argument("--docs-img", help="also copy the Fig. 2 plot into this folder (docs/img)")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    robot = os.path.join(args.fmu_dir, "ContinuumRobot.fmu")
    ctrl = os.path.join(args.fmu_dir, "AftcController.fmu")
    runs = {name: closed_loop(robot, ctrl, name, t_end=args.t_end) for name in ("aftc", "pid", "afftc")}
    results = {name: summary(run) for name, run in runs.items()}
    print(f"Paper scenario through fmpy, {args.t_end:g} s at 1 ms (our plant model, see docs/results.md):\n")
    print(table(results))
    plots(runs, args.out)
    for name, run in runs.items():
        np.savetxt(os.path.join(args.out, f"{name}.csv"), np.column_stack(list(run.values())),
                   delimiter=",", header=",".join(run.keys()), comments="")
    print(f"\nplots and per-sample CSVs written to {args.out}/")
    if args.docs_img:
        os.makedirs(args.docs_img, exist_ok=True)
        shutil.copy(os.path.join(args.out, "fig2_tracking_errors.png"), args.docs_img)
        print(f"Fig. 2 copied to {args.docs_img}/")
