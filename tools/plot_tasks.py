"""Plots of the seesaw, the unicycle (figure 12) and the juggler (figure 9) from their traces.

    .venv/bin/python tools/plot_tasks.py seesaw out/seesaw.npz out/seesaw_plot.png
    .venv/bin/python tools/plot_tasks.py unicycle out/unicycle.npz out/unicycle_fig12.png
    .venv/bin/python tools/plot_tasks.py juggle out/fig9 out/juggle_fig9.png   (cascade/shower/fountain.npz)
(matplotlib is a development dependency only)
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def seesaw(trace, png):
    z = np.load(trace)
    t = z["t"]
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    axes[0].plot(t, np.degrees(z["sig_plank_angle"]), "k-", lw=1)
    axes[0].set_ylabel("plank angle (deg)")
    for side, style in ((0, "b-"), (1, "r-")):
        axes[1].plot(t, np.degrees(z["sig_knee"][:, side]), style, lw=0.8, label=("left", "right")[side])
    axes[1].set_ylabel("knee (deg)")
    axes[1].set_xlabel("time (s)")
    axes[1].legend(loc="upper right")
    axes[0].set_title("Riding a seesaw: plank angle and the riders' knees")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def unicycle(trace, png):
    z = np.load(trace)
    t = z["t"]
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    axes[0].plot(t, z["sig_x"], "k-", lw=1)
    axes[0].plot(t, z["sig_x_desired"], "k--", lw=0.8)
    axes[0].set_ylabel("position (m)")
    axes[1].plot(t, z["sig_xdot"], "k-", lw=1)
    axes[1].plot(t, z["sig_xdot_desired"], "k--", lw=0.8)
    axes[1].set_ylabel("speed (m/s)")
    axes[1].set_xlabel("time (s)")
    axes[0].set_title("Figure 12: the unicycle's position and speed, desired values dashed")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def juggle(folder, png):
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.5), sharey=True)
    for ax, pattern in zip(axes, ("cascade", "shower", "fountain")):
        z = np.load(os.path.join(folder, f"{pattern}.npz"))
        t, pos = z["t"], z["sig_ball_pos"]
        late = t >= t[-1] - 4.0
        for b in range(pos.shape[1]):
            ax.plot(pos[late, b, 1], pos[late, b, 2], lw=0.8)
        ax.set_title(pattern)
        ax.set_xlabel("across the body, y (m)")
        ax.set_aspect("equal", adjustable="datalim")
    axes[0].set_ylabel("height (m)")
    fig.suptitle("Figure 9: ball paths in the cascade, shower and fountain")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    kind, src, out = sys.argv[1:4]
    {"seesaw": seesaw, "unicycle": unicycle, "juggle": juggle}[kind](src, out)
