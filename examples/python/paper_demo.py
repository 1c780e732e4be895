"""The paper's closed-loop scenario through fmpy, for AFTC, PID and AFFTC: prints the RMSE and
bound table beside the paper's Table 2 and writes the plots of the paper's Figs. 2-5.

    python examples/python/paper_demo.py --out results        (what `make demo` runs)
"""

import argparse
import os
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
    joints = [("θ", "1"), ("φ", "2")]

    # Fig. 2: tracking errors with the prescribed bounds.
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for ax, (joint, i) in zip(axes, joints):
        for name, run in runs.items():
            ax.plot(run["time"], run["e1_" + i], color=COLORS[name], lw=1, label=LABELS[name])
        ax.plot(t, runs["aftc"]["k_b" + i], "k--", lw=1, label="k_b(t), k_c(t)")
        ax.plot(t, runs["aftc"]["k_c" + i], "k--", lw=1)
        lim = 3 * max(abs(runs["aftc"]["k_b" + i][-1]), runs["aftc"]["k_c" + i][-1])
        ax.set_ylim(-lim, lim)
        ax.axvline(10, color="grey", lw=0.5)
        ax.set_ylabel(f"e1 of {joint} (rad)")
        ax.legend(loc="upper right", fontsize=8)
    axes[0].set_title("Fig. 2: tracking errors (faults from t = 10 s); y range clipped to the bounds")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig2_tracking_errors.png"), dpi=120)

    # Fig. 3: driving forces.
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for ax, (joint, i) in zip(axes, joints):
        for name, run in runs.items():
            ax.plot(run["time"], run["u_F" + i], color=COLORS[name], lw=1, label=LABELS[name])
        ax.set_ylim(-30, 30)
        ax.set_ylabel(f"u_F{i} ({joint}) (N)")
        ax.legend(loc="upper right", fontsize=8)
    axes[0].set_title("Fig. 3: commanded driving forces (AFFTC saturates; y range clipped)")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig3_driving_forces.png"), dpi=120)

    # Fig. 4: FAT approximation error ε_Z = Δξ − Ŵᵀφ (25) of AFTC.
    a = runs["aftc"]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for ax, (joint, i) in zip(axes, joints):
        ax.plot(t, a["xi" + i], color="grey", lw=1, label="Δξ (true, from the plant)")
        ax.plot(t, a["fat" + i], color="tab:blue", lw=1, label="Ŵᵀφ")
        ax.plot(t, a["xi" + i] - a["fat" + i], color="tab:red", lw=1, label="ε_Z = Δξ − Ŵᵀφ")
        ax.set_ylabel(f"{joint} (N)")
        ax.legend(loc="upper right", fontsize=8)
    axes[0].set_title("Fig. 4: FAT approximation error of AFTC")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig4_fat_error.png"), dpi=120)

    # Fig. 5: disturbance-observer error δ̃ = δ̂ − δ with δ = d + ε_Z (27).
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for ax, (joint, i) in zip(axes, joints):
        delta = a["d" + i] + a["xi" + i] - a["fat" + i]
        ax.plot(t, delta, color="grey", lw=1, label="δ = d + ε_Z")
        ax.plot(t, a["delta_hat" + i], color="tab:blue", lw=1, label="δ̂")
        ax.plot(t, a["delta_hat" + i] - delta, color="tab:red", lw=1, label="δ̃ = δ̂ − δ")
        ax.set_ylabel(f"{joint} (N)")
        ax.legend(loc="upper right", fontsize=8)
    axes[0].set_title("Fig. 5: disturbance-observer error of AFTC")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig5_observer_error.png"), dpi=120)
    plt.close("all")


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--fmu-dir", default="fmu")
    p.add_argument("--out", default="results")
    p.add_argument("--t-end", type=float, default=60.0)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    robot = os.path.join(args.fmu_dir, "ContinuumRobot.fmu")
    ctrl = os.path.join(args.fmu_dir, "AftcController.fmu")
    runs = {name: closed_loop(robot, ctrl, name, t_end=args.t_end) for name in ("aftc", "pid", "afftc")}
    results = {name: summary(run) for name, run in runs.items()}
    print(f"Paper scenario through fmpy, {args.t_end:g} s at 1 ms (our plant model, see README):\n")
    print(table(results))
    plots(runs, args.out)
    for name, run in runs.items():
        np.savetxt(os.path.join(args.out, f"{name}.csv"), np.column_stack(list(run.values())),
                   delimiter=",", header=",".join(run.keys()), comments="")
    print(f"\nplots and per-sample CSVs written to {args.out}/")
