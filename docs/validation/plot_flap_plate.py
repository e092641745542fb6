#!/usr/bin/python3
"""Plots of the flapping plate (seed 2.4.2, Chimakurthi et al. 2009 Case 4) from the
probe CSVs of `alula run configs/flap_plate/<config>.json -o <outdir>/<config>`.

usage: /usr/bin/python3 docs/validation/plot_flap_plate.py <outdir> <docs/validation>

Writes flap_plate_5hz.png and flap_plate_30hz.png, and prints per config the error
against the 5 Hz reference (RMS and largest over its points), the energy balance
max |W - dE| / max W, and the largest tip rotation. numpy-free (Debian's
python3-matplotlib brings numpy, but the measures are plain Python, as in the tests)."""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REF = os.path.join(HERE, "..", "..", "tests", "data", "chimakurthi2009", "case4_5hz_tip.dat")


def read(path):
    with open(os.path.join(path, "probes.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def interpolate(x, y, xi):
    if xi <= x[0]:
        return y[0]
    for k in range(1, len(x)):
        if x[k] >= xi:
            s = (xi - x[k - 1]) / (x[k] - x[k - 1])
            return y[k - 1] + s * (y[k] - y[k - 1])
    return y[-1]


def reference():
    pts = []
    with open(REF) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                a, b = line.split()[:2]
                pts.append((float(a), float(b)))
    return pts


def measures(d, ref):
    errs = [interpolate(d["cycles"], d["tip_z_over_span"], tf) - z for tf, z in ref]
    rms = math.sqrt(sum(e * e for e in errs) / len(errs))
    W, K, U = d["clamp_work"], d["kinetic"], d["strain"]
    bal = max(abs(W[i] - (K[i] - K[0] + U[i] - U[0])) for i in range(len(W)))
    return rms, max(abs(e) for e in errs), bal / max(abs(w) for w in W)


def main():
    out, docs = sys.argv[1], sys.argv[2]
    ref = reference()
    runs = {}
    for c in ["case4_5hz", "case4_5hz_16x6", "case4_30hz", "case4_30hz_16x6"]:
        p = os.path.join(out, c)
        if os.path.exists(os.path.join(p, "probes.csv")):
            runs[c] = read(p)
    for c, d in runs.items():
        rms, worst, bal = measures(d, ref)
        rot = max(d["tip_rotation_angle"]) * 180 / math.pi
        line = f"{c}: energy balance {bal:.4f}, largest tip rotation {rot:.1f} deg"
        if "5hz" in c:
            line += f", against the reference RMS {rms:.4f} largest {worst:.4f}"
        print(line)

    A = 17 * math.pi / 180
    fig, ax = plt.subplots(figsize=(8, 4.5))
    tf = [i / 400 * 4 for i in range(401)]
    ax.plot(tf, [math.sin(A * (1 - math.cos(2 * math.pi * x))) for x in tf], "k:",
            lw=1, label="rigid plate, sin beta")
    ax.plot([p[0] for p in ref], [p[1] for p in ref], "ko", ms=3,
            label="Chimakurthi et al. 2009 (digitised)")
    for c, style in [("case4_5hz", "C0-"), ("case4_5hz_16x6", "C1--")]:
        if c in runs:
            ax.plot(runs[c]["cycles"], runs[c]["tip_z_over_span"], style, lw=1.2,
                    label="Alula " + ("32x9" if c == "case4_5hz" else "16x6"))
    ax.set_xlabel("t f (cycles)")
    ax.set_ylabel("tip z / span")
    ax.set_title("Flapping plate, 5 Hz (seed 2.4.2, Case 4)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(docs, "flap_plate_5hz.png"), dpi=110)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for c, style in [("case4_30hz", "C0-"), ("case4_30hz_16x6", "C1--")]:
        if c in runs:
            lab = "32x9" if c == "case4_30hz" else "16x6"
            a1.plot(runs[c]["cycles"], runs[c]["tip_z_over_span"], style, lw=1.2, label=lab)
            a2.plot(runs[c]["cycles"],
                    [r * 180 / math.pi for r in runs[c]["tip_rotation_angle"]], style,
                    lw=1.2, label=lab)
    a1.plot(tf, [math.sin(A * (1 - math.cos(2 * math.pi * x))) for x in tf], "k:", lw=1,
            label="rigid plate")
    a1.set_ylabel("tip z / span")
    a1.set_title("Flapping plate, 30 Hz (seed 2.4.2, Case 4)")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a2.set_ylabel("tip rotation from the start (deg, folded to 0-180)")
    a2.set_xlabel("t f (cycles)")
    a2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(docs, "flap_plate_30hz.png"), dpi=110)


if __name__ == "__main__":
    main()
