#!/usr/bin/python3
"""Hover of the seed's MAV wing: thrust, lift and passive pitch over the cycles.

Usage: plot_hover.py FLEX_DIR RIGID_DIR OUT_PNG
  FLEX_DIR   output of `alula run configs/mav_wing/hover_uvlm.json`
  RIGID_DIR  output of `alula run configs/mav_wing/hover_rigid.json`
Reads probes.csv of both (columns cycles, air_force_y = thrust, air_lift, pitch_z) and
draws thrust and lift against t f with beta = A cos(2 pi f t), and the flexible wing's
pitch about the spar. Prints the cycle means of the thrust.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def load(d):
    return np.genfromtxt(d + "/probes.csv", delimiter=",", names=True)


def cycle_means(p, key):
    c = p["cycles"]
    out = []
    for k in range(int(np.floor(c[-1] + 1e-9))):
        m = (c >= k - 1e-9) & (c <= k + 1 + 1e-9)
        out.append(np.trapz(p[key][m], c[m]))
    return out


def main():
    flex, rigid, png = load(sys.argv[1]), load(sys.argv[2]), sys.argv[3]
    for name, p in (("flexible", flex), ("rigid", rigid)):
        print(name, "cycle-mean thrust (N):", ["%.5f" % v for v in cycle_means(p, "air_force_y")])
        print(name, "cycle-mean lift (N):", ["%.5f" % v for v in cycle_means(p, "air_lift")])
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for name, p, st in (("flexible", flex, "-"), ("rigid", rigid, "--")):
        ax[0].plot(p["cycles"], p["air_force_y"], st, label=name)
        ax[1].plot(p["cycles"], p["air_lift"], st, label=name)
    ax[0].set_ylabel("thrust F_y (N)")
    ax[1].set_ylabel("lift F_z (N)")
    c = flex["cycles"]
    ax[2].plot(c, np.degrees(flex["pitch_z"]), label="passive pitch (spring)")
    ax[2].plot(c, 40 * np.cos(2 * np.pi * c) / 4, ":", label="beta / 4")
    ax[2].set_ylabel("deg")
    ax[2].set_xlabel("t f (cycles)")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(loc="upper right", fontsize=8)
        for k in np.arange(0, c[-1] + 0.01, 0.5):
            a.axvline(k, color="0.8", lw=0.5)
    fig.suptitle("MAV wing in hover, f = 10 Hz, +-40 deg (stroke ends at t f = k/2)")
    fig.tight_layout()
    fig.savefig(png, dpi=90)


if __name__ == "__main__":
    main()
