#!/usr/bin/python3
"""The rigid MAV wing in hover: the quasi-steady blade-element model against the free wake.

Usage: plot_quasi_steady.py QS_DIR UVLM_DIR OUT_PNG
  QS_DIR    output of `alula run examples/third_party/configs/hover_quasi_steady.json`
  UVLM_DIR  output of `alula run configs/mav_wing/hover_rigid.json`
Prints, per cycle, the cycle means of thrust (air_force_y) and lift (air_force_z) from
the integral probe air_impulse (exact to the accepted steps), and over the last cycle
the first harmonics' amplitudes and the peaks; draws thrust and lift against t f over
the last cycle, with the quasi-steady model's translational and added-mass parts.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def load(d):
    return np.genfromtxt(d + "/probes.csv", delimiter=",", names=True)


def at(p, key, tc):
    return np.interp(tc, p["cycles"], p[key])


def cycle_means(p, key, f=10.0):
    n = int(np.floor(p["cycles"][-1] + 1e-9))
    return [(at(p, key, k + 1) - at(p, key, k)) * f for k in range(n)]


def last_cycle(p):
    n = np.floor(p["cycles"][-1] + 1e-9)
    m = (p["cycles"] >= n - 1 - 1e-9) & (p["cycles"] <= n + 1e-9)
    return m, n


def harmonic(p, key, k):
    """Amplitude of harmonic k over the last cycle (rows uniform in t f)."""
    m, n = last_cycle(p)
    c, y = p["cycles"][m][:-1], p[key][m][:-1]
    return 2.0 * abs(np.mean(y * np.exp(-2j * np.pi * k * c)))


def main():
    qs, uv, png = load(sys.argv[1]), load(sys.argv[2]), sys.argv[3]
    print("| model | quantity | " + " | ".join("cycle %d" % (k + 1) for k in range(3)) + " |")
    print("|---|---|---|---|---|")
    for name, p in (("quasi-steady", qs), ("uvlm", uv)):
        for q, key in (("thrust", "air_impulse_y"), ("lift", "air_impulse_z"),
                       ("spanwise x", "air_impulse_x")):
            print("| %s | %s (N) | " % (name, q) +
                  " | ".join("%.5f" % v for v in cycle_means(p, key)) + " |")
    for name, p in (("quasi-steady", qs), ("uvlm", uv)):
        m, n = last_cycle(p)
        for q, key in (("thrust", "air_force_y"), ("lift", "air_force_z")):
            print("%s %s, cycle %d: max %.4f N at t f = %.3f, min %.4f N, harmonics 1: %.4f,"
                  " 2: %.4f N" % (name, q, n, p[key][m].max(),
                                  p["cycles"][m][np.argmax(p[key][m])] - (n - 1),
                                  p[key][m].min(), harmonic(p, key, 1), harmonic(p, key, 2)))
    fig, ax = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for i, (q, key) in enumerate((("thrust (y)", "air_force_y"), ("lift (z)", "air_force_z"))):
        for name, p, st in (("uvlm (free wake)", uv, "-"), ("quasi-steady", qs, "--")):
            m, n = last_cycle(p)
            ax[i].plot(p["cycles"][m] - (n - 1), p[key][m], st, label=name)
        m, n = last_cycle(qs)
        part = key.replace("air_force", "air_force_translational")
        ax[i].plot(qs["cycles"][m] - (n - 1), qs[part][m], ":", label="QS translational")
        part = key.replace("air_force", "air_force_added_mass")
        ax[i].plot(qs["cycles"][m] - (n - 1), qs[part][m], "-.", label="QS added mass")
        ax[i].set_ylabel(q + " (N)")
        ax[i].grid(True, alpha=0.3)
        ax[i].axhline(0.0, color="k", lw=0.5)
    ax[0].legend(fontsize=8)
    ax[1].set_xlabel("t f over the third cycle (0: top of the stroke, 0.5: bottom)")
    fig.suptitle("Rigid MAV wing in hover, f = 10 Hz, +-40 deg: quasi-steady vs free wake")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main()
