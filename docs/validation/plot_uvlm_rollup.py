#!/usr/bin/python3
"""The free wake of a sudden start rolling up at the tips (configs/uvlm).

    plot_uvlm_rollup.py <run dir> <figure>

<run dir> is the output of
    alula run configs/uvlm/sudden_start_ar4.json -o <run dir> --set /output/vtu=true
        --set /output/vtu_interval=0.5 --set /aerodynamics/0/core_radius=0.05
        --set /constants/steps_per_chord=8 --set /aerodynamics/0/wake_rows=80
(the lattice and wake uvlm draws itself, part "air"); the last frame is drawn: the
lattice and the wake rings coloured by circulation, seen from behind and from the side,
and the cross-flow section of the wake 8 chords behind the trailing edge.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from plot_mav_wing import VTK_QUAD, cells, read_pvd, read_vtu  # noqa: E402


def main(run, out):
    frames = read_pvd(Path(run) / "air.pvd")
    t, file = frames[-1]
    pts, conn, off, types = read_vtu(file)
    quads = cells(pts, conn, off, types, VTK_QUAD)
    fig = plt.figure(figsize=(12, 4.2))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.add_collection3d(Poly3DCollection(quads, facecolor="C0", alpha=0.3,
                                         edgecolor="k", linewidth=0.1))
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect((hi[0] - lo[0], 2.5 * (hi[1] - lo[1]), 6 * (hi[2] - lo[2])))
    ax.view_init(elev=25, azim=-125)
    ax.set_xlabel("x / c")
    ax.set_ylabel("y / c")
    ax.set_zlabel("z / c")
    ax.set_title("lattice and wake (z stretched 6 x)")
    # Cross-flow sections of the wake: its vertices a few chords behind the trailing
    # edge, in spanwise order (the wake's rows are spanwise lines of vertices).
    ax = fig.add_subplot(1, 2, 2)
    for d, col in ((1.0, "C0"), (4.0, "C1"), (8.0, "C2")):
        sel = np.abs(pts[:, 0] - (1.0 + d)) < 0.07
        order = np.argsort(pts[sel, 1])
        ax.plot(pts[sel, 1][order], pts[sel, 2][order], ".-", color=col, ms=4,
                label=f"{d:.0f} chords behind the trailing edge")
    ax.set_xlabel("y / c (root at 0, tip at 2)")
    ax.set_ylabel("z / c")
    ax.set_title("wake cross sections: the tip vortex rolls up")
    ax.legend(fontsize=8)
    fig.suptitle(f"Sudden start, A = 4, alpha = 5 deg, free wake, U t / c = {10 * t:.1f}")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
