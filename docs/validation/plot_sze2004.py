#!/usr/bin/env python3
"""Plots of the Sze, Liu & Lo (2004) shell benchmarks from Alula's probe CSVs.

Run the configs first (each writes <out>/<config stem>/probes.csv), e.g.

    for c in configs/sze2004/sze3*.json; do alula run $c -o out/$(basename $c .json); done
    python3 docs/validation/plot_sze2004.py out docs/validation

Needs Debian's python3-matplotlib. One PNG per benchmark (sze31.png ... sze36.png):
the load factor against every reported displacement, both meshes, and the published
reference where the repository has it (tests/data/sze2004). A benchmark whose runs are
missing is skipped with a note. For 3.3, 3.5 and 3.6 the script also prints the mesh
comparison of tests/validation/test_sze2004_meshes_full.cpp (same method, see there).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REFERENCE = os.path.join(HERE, "..", "..", "tests", "data", "sze2004")

# benchmark: (title, coarse, fine, [(column, label, sign)], load point column,
#             reference (file in tests/data/sze2004, its label, its column per curve))
# sign: the plotted quantity is sign * column (the paper's conventions).
BENCHMARKS = {
    "sze31": ("3.1 cantilever under end shear", "sze31_8x1", "sze31_16x1",
              [("tip_x", "-u_tip", -1), ("tip_z", "w_tip", 1)], None,
              ("sze31_ref.dat", "Sze et al. 2004", [1, 2])),
    "sze32": ("3.2 cantilever under end moment", "sze32_8x1", "sze32_16x1",
              [("tip_x", "-u_tip", -1), ("tip_z", "w_tip", 1)], None,
              ("sze32_ref.dat", "exact", [2, 4])),
    "sze33": ("3.3 slit annular plate, lifting line force", "sze33_6x30", "sze33_10x80",
              [("A", "W_A", 1), ("B", "W_B", 1)], "A", None),
    "sze35": ("3.5 pull-out of an open-ended cylinder", "sze35_16x24", "sze35_24x36",
              [("wA", "w_A", 1), ("B", "-u_B", -1), ("C", "-u_C", -1)], "wA", None),
    "sze36": ("3.6 pinched cylinder on rigid diaphragms", "sze36_40x40", "sze36_48x48",
              [("A", "-W_A", -1), ("B", "U_B", 1)], "A", None),
}


def read_probes(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    return {h: [float(r[k]) for r in rows[1:]] for k, h in enumerate(head)}


def read_reference(name):
    rows = []
    with open(os.path.join(REFERENCE, name)) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                rows.append([float(v) for v in line.split()])
    return rows


def interpolate(x, y, at):
    for k in range(1, len(x)):
        if x[k] >= at:
            w = (at - x[k - 1]) / (x[k] - x[k - 1])
            return (1 - w) * y[k - 1] + w * y[k]
    return y[-1]


def compare(coarse, fine, column, load_point):
    """The mesh comparison of test_sze2004_meshes_full.cpp: the worst difference at
    equal lambda off the snap-through, and at equal load-point displacement on it
    (where the fine path's load point moves by more than twice its initial displacement
    per unit load), over the largest |value|; and the worst lambda difference there."""
    lf, pf = fine["lambda"], fine[load_point]
    largest = max(abs(v) for v in fine[column])
    initial = abs(pf[1] / lf[1])
    sign = -1.0 if pf[-1] < 0 else 1.0
    sc = [sign * v for v in coarse[load_point]]
    worst, worst_snap, worst_lambda, compared, in_snap = 0.0, 0.0, 0.0, 0, 0
    for i in range(1, len(lf)):
        slope = abs((pf[i] - pf[i - 1]) / (lf[i] - lf[i - 1]))
        nxt = abs((pf[i + 1] - pf[i]) / (lf[i + 1] - lf[i])) if i + 1 < len(lf) else 0.0
        if max(slope, nxt) > 2 * initial:
            s = sign * pf[i]
            worst_snap = max(worst_snap,
                             abs(interpolate(sc, coarse[column], s) - fine[column][i]) / largest)
            worst_lambda = max(worst_lambda, abs(interpolate(sc, coarse["lambda"], s) - lf[i]))
            in_snap += 1
            continue
        d = abs(interpolate(coarse["lambda"], coarse[column], lf[i]) - fine[column][i])
        worst = max(worst, d / largest)
        compared += 1
    return worst, worst_snap, worst_lambda, compared, in_snap


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "out"
    dest = sys.argv[2] if len(sys.argv) > 2 else HERE
    for key, (title, coarse, fine, columns, load_point, ref) in BENCHMARKS.items():
        runs = {}
        for mesh in (coarse, fine):
            p = os.path.join(out, mesh, "probes.csv")
            if os.path.exists(p):
                runs[mesh] = read_probes(p)
        if not runs:
            print(f"{key}: no runs under {out}/ ({coarse}, {fine}); skipped")
            continue
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for c, (column, label, sign) in enumerate(columns):
            for mesh, style in ((fine, "-"), (coarse, "--")):
                if mesh in runs:
                    p = runs[mesh]
                    ax.plot([sign * v for v in p[column]], p["lambda"], style,
                            color=colours[c], marker="." if style == "-" else None,
                            markersize=3, label=f"{label}, Alula {mesh.split('_')[-1]}")
            if ref is not None:
                rows = read_reference(ref[0])
                col = ref[2][c]
                ax.plot([r[col] for r in rows], [r[0] for r in rows], "o",
                        color=colours[c], fillstyle="none", markersize=5,
                        label=f"{label}, {ref[1]}")
        ax.set_xlabel("displacement")
        ax.set_ylabel("load factor P / P_max")
        ax.set_title(f"Sze, Liu & Lo (2004) {title}", fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        png = os.path.join(dest, f"{key}.png")
        fig.savefig(png, dpi=110)
        plt.close(fig)
        print(f"{key}: wrote {png}")
        if load_point and coarse in runs and fine in runs:
            for column, label, sign in columns:
                worst, snap, dl, n, m = compare(runs[coarse], runs[fine], column,
                                                load_point)
                jump = (f", {100 * snap:.2f}% at equal load-point displacement in the "
                        f"snap-through ({m} points, lambda within {dl:.4f})" if m else "")
                print(f"  {label}: meshes differ by at most {100 * worst:.2f}% of its "
                      f"largest value at equal lambda ({n} points){jump}; final "
                      f"{sign * runs[fine][column][-1]:.4f} ({fine}), "
                      f"{sign * runs[coarse][column][-1]:.4f} ({coarse})")


if __name__ == "__main__":
    main()
