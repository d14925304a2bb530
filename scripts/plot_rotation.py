#!/usr/bin/python3
"""Draws DIR/rotation.png from DIR/rotation.json (lsma verify rotation): spurious forces
under a rigid rotation against the angle, for the Born model, the linear LSMA springs and
the node-frame forces, intact and with 10 % of the springs broken."""
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(directory):
    with open(f"{directory}/rotation.json") as f:
        data = json.load(f)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    floor = 1e-17  # round-off shown at the bottom of the log axis
    for ax, key, title in zip(axes, ["intact", "broken"], ["intact lattice", "10 % of the springs broken"]):
        rows = data[key]
        deg = [r["theta_deg"] for r in rows]
        for name, label, style in [("born", "Born (normal + shear springs)", "o-"),
                                   ("lsma_global", "LSMA, global displacement differences", "s-"),
                                   ("node_frame_phi", "LSMA node frame (phi)", "^--"),
                                   ("node_frame_chords", "LSMA node frame (chords)", "v:")]:
            ax.loglog(deg, [max(r[name], floor) for r in rows], style, label=label)
        ax.set_title(title)
        ax.set_xlabel("rigid rotation theta [deg]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("largest spurious nodal force / (|S| L0)")
    axes[0].legend(fontsize=8)
    fig.suptitle("Rigid rotation of a lattice: spurious spring forces (paper Fig. 1)")
    fig.tight_layout()
    fig.savefig(f"{directory}/rotation.png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
