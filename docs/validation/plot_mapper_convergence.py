#!/usr/bin/python3
"""Interpolation error of a smooth field against the node spacing for every in-tree
mapper, from the `mapper_convergence` line of the conformance harness (the plate of
2m x 6m elements with normal offsets, or triads for rigid_attachment, and a 3m x 10m
lattice, m = 2, 4, 8), so the figure is what `alula conformance` measures:

    plot_mapper_convergence.py build/bin/alula docs/validation/mapper_convergence.png
"""
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CASES = [  # label, type, --params, marker
    ("nearest (degree 0)", "nearest", None, "v"),
    ("rigid_attachment (1, triads)", "rigid_attachment", None, "D"),
    ("mls_rbf linear (1)", "mls_rbf", None, "o"),
    ("rbf_global Wendland (1)", "rbf_global", None, "s"),
    ("rbf_global thin plate (1)", "rbf_global", '{"kernel": "thin_plate"}', "x"),
    ("mls_rbf quadratic (2)", "mls_rbf", '{"basis": "quadratic"}', "^"),
]
SPACING = [0.1 / (2 * m) for m in (2, 4, 8)]  # chordwise node spacing (m)


def errors(alula, type_name, params):
    cmd = [alula, "conformance", type_name]
    if params:
        cmd += ["--params", params]
    out = subprocess.run(cmd, capture_output=True, text=True).stdout
    line = next(l for l in out.splitlines() if "mapper_convergence" in l)
    return [float(e) for e in re.findall(r"([0-9.]+e[-+][0-9]+) \(\d+ pts\)", line)], line


def main(alula, out):
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for label, type_name, params, marker in CASES:
        e, line = errors(alula, type_name, params)
        print(line)
        ax.loglog([h * 1e3 for h in SPACING], e, "-" + marker, label=label)
    for p, style in ((1, ":"), (2, "--"), (3, "-.")):
        h0 = SPACING[0] * 1e3
        ax.loglog([h0, SPACING[-1] * 1e3], [3e-2 * 1.0, 3e-2 * (SPACING[-1] / SPACING[0]) ** p],
                  "k" + style, lw=0.7, label=f"slope {p}")
    ax.set_xlabel("node spacing h (mm)")
    ax.set_ylabel("largest error of a smooth field at the lattice points")
    ax.set_title("interface mappers: error against refinement of both meshes")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
