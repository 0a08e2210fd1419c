"""Figure 5 of the paper from a swing trace: swing angle; knee and elbow with their set points dashed.

    .venv/bin/python tools/plot_fig5.py out/swing.npz out/swing_fig5.png
(matplotlib is a development dependency only)
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def switches(meta):
    t, out = 0.0, []
    for part in meta["params"]["schedule"].split(","):
        t += float(part.split(":")[1])
        out.append(t)
    return out[:-1]


def main(trace, png):
    z = np.load(trace)
    meta = json.loads(str(z["meta"]))
    t = z["t"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    rows = [("swing angle (deg)", "sig_swing_angle", None), ("knee (deg)", "sig_knee", "sig_knee_desired"),
            ("elbow (deg)", "sig_elbow", "sig_elbow_desired")]
    for ax, (label, actual, desired) in zip(axes, rows):
        ax.plot(t, np.degrees(z[actual]), "k-", lw=1)
        if desired:
            ax.plot(t, np.degrees(z[desired]), "k--", lw=0.8)
        for s in switches(meta):
            ax.axvline(s, color="0.5", ls="--", lw=0.8)
        ax.set_ylabel(label)
    axes[0].set_title(f"Pumping a swing: {meta['params']['schedule']} from {meta['params']['start_angle']:g} deg")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main(*sys.argv[1:3])
