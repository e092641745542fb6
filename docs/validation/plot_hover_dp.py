#!/usr/bin/python3
"""Fig. 12 of the seed: Delta p on the lattice at the eight stroke positions of a cycle.

Reads the uvlm part's PVD/VTU series of an `alula run` directory (plain XML with raw
appended binary data: the standard library and numpy), picks the frames at
t f = n - 1 + k / 8, k = 0 .. 7 of cycle n (beta = 40 cos(2 pi f t): 40 deg down, 28.3
down, 0 down, -28.3 down, -40, -28.3 up, 0 up, 28.3 up), and draws an 8 x 3 grid of
panels: rows the positions, columns delta_p, its circulatory part and its added-mass
part (uvlm's cell fields, Pa), each on the lattice seen from above: the planform in its
own spanwise/chordwise plane at that instant (the best-fit plane of the lattice's
points; spanwise axis from the flap hinge towards the tip, chordwise axis the global -y
direction in that plane, leading edge at the top). One symmetric colour scale per
column over the eight frames. Prints each frame's time, its offset from the wanted
stroke position (in aerodynamic steps: 0 when the frame lands on an event) and the
peaks of the three fields with where they are.

    /usr/bin/python3 docs/validation/plot_hover_dp.py RUN_DIR CYCLE OUT.png
        [--part air] [--frequency 10] [--steps 40]
"""

import argparse
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

FIELDS = ["delta_p", "delta_p_circulatory", "delta_p_added_mass"]
TITLES = ["$\\Delta p$", "circulatory part", "added-mass part"]

_VTK_TYPES = {
    "Float64": np.float64,
    "Float32": np.float32,
    "Int64": np.int64,
    "Int32": np.int32,
    "UInt8": np.uint8,
    "UInt64": np.uint64,
}


def read_pvd(path):
    """(timestep, file) pairs of a PVD collection, in file order."""
    root = ET.parse(path).getroot()
    base = os.path.dirname(path)
    return [
        (float(d.get("timestep")), os.path.join(base, d.get("file")))
        for d in root.iter("DataSet")
    ]


def read_vtu(path):
    """Points, cell connectivity/offsets and the cell arrays of an appended-raw VTU."""
    with open(path, "rb") as fh:
        raw = fh.read()
    start = raw.index(b"<AppendedData")
    data0 = raw.index(b"_", start) + 1  # appended block starts after the underscore
    header = raw[:start].decode() + "</VTKFile>"
    root = ET.fromstring(header.replace("<AppendedData", "<!--"))
    byte_order = "<" if root.get("byte_order") == "LittleEndian" else ">"
    htype = np.dtype(_VTK_TYPES[root.get("header_type", "UInt32")]).newbyteorder(byte_order)

    def array(el):
        off = data0 + int(el.get("offset"))
        nbytes = int(np.frombuffer(raw, dtype=htype, count=1, offset=off)[0])
        dt = np.dtype(_VTK_TYPES[el.get("type")]).newbyteorder(byte_order)
        a = np.frombuffer(raw, dtype=dt, count=nbytes // dt.itemsize,
                          offset=off + htype.itemsize)
        nc = int(el.get("NumberOfComponents", "1"))
        return a.reshape(-1, nc) if nc > 1 else a

    piece = root.find("UnstructuredGrid/Piece")
    out = {"points": array(piece.find("Points/DataArray")), "cells": {}}
    for el in piece.find("Cells"):
        out[el.get("Name")] = array(el)
    for el in piece.find("CellData"):
        out["cells"][el.get("Name")] = array(el)
    tv = root.find("UnstructuredGrid/FieldData/DataArray")
    out["time"] = float(array(tv)[0]) if tv is not None else None
    return out


def lattice_polygons(v):
    """The lattice's quads (not the wake's) in planform coordinates (span, chord)."""
    conn, offs = v["connectivity"], v["offsets"]
    starts = np.concatenate([[0], offs[:-1]])
    # uvlm draws the lattice first, then the wake; the wake cells carry their core
    # radius (> 0 in the hover configs), the lattice cells 0.
    lattice = np.nonzero(v["cells"]["core_radius"] == 0.0)[0]
    quads = [conn[starts[c]:offs[c]] for c in lattice]
    used = np.unique(np.concatenate(quads))
    P = v["points"][used]
    centre = P.mean(axis=0)
    # Best-fit plane: the normal is the singular vector of the smallest spread.
    _, _, vt = np.linalg.svd(P - centre)
    normal = vt[2]
    chord = np.array([0.0, -1.0, 0.0])  # the thrust axis reversed: leading to trailing
    chord -= np.dot(chord, normal) * normal
    chord /= np.linalg.norm(chord)
    span = np.cross(normal, chord)  # in plane, pointing from the hinge to the lattice
    if np.dot(span, centre) < 0.0:
        span = -span
    X = v["points"]
    xy = np.stack([X @ span, -(X @ chord)], axis=1)  # leading edge up
    return lattice, [xy[q] for q in quads]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("cycle", type=int, help="1-based: cycle n spans t f in [n-1, n)")
    ap.add_argument("png")
    ap.add_argument("--part", default="air", help="the uvlm instance's label")
    ap.add_argument("--frequency", type=float, default=10.0)
    ap.add_argument("--steps", type=int, default=40, help="aerodynamic steps per cycle")
    a = ap.parse_args()

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    series = read_pvd(os.path.join(a.run_dir, a.part + ".pvd"))
    times = np.array([t for t, _ in series])
    frames = []
    for k in range(8):
        want = (a.cycle - 1 + k / 8.0) / a.frequency
        i = int(np.argmin(np.abs(times - want)))
        if abs(times[i] - want) > 1e-9 * max(1.0, want) + 1e-12:
            sys.exit(
                f"no VTU frame at t = {want:.6g} s (nearest {times[i]:.6g}): write VTU "
                f"every 1/(8 f) with steps a multiple of 8"
            )
        frames.append((k, times[i], read_vtu(series[i][1])))

    # A run by an older uvlm draws delta_p alone: its columns are the fields it has.
    fields = [f for f in FIELDS if f in frames[0][2]["cells"]]
    if "delta_p" not in fields:
        sys.exit("the VTU frames have no delta_p cell field")
    titles = [TITLES[FIELDS.index(f)] for f in fields]
    nf = len(fields)
    data = []
    for k, t, v in frames:
        lattice, polys = lattice_polygons(v)
        vals = [np.asarray(v["cells"][f])[lattice] for f in fields]
        data.append((k, t, polys, vals))
    vmax = [max(np.abs(d[3][j]).max() for d in data) for j in range(nf)]

    fig, axes = plt.subplots(8, nf, figsize=(3.3 * nf, 17), sharex=True, sharey=True,
                             squeeze=False)
    print("k  t (s)     offset (steps) beta (deg)   for dp, dp_c, dp_am (Pa): the peak at (span, chord) mm, the panels' mean |.|")
    for row, (k, t, polys, vals) in enumerate(data):
        tf = t * a.frequency
        beta = 40.0 * np.cos(2.0 * np.pi * tf)
        phase = tf % 1.0
        half = ("top" if abs(phase) < 1e-6 or abs(phase - 1) < 1e-6
                else "bottom" if abs(phase - 0.5) < 1e-6
                else "down" if phase < 0.5 else "up")
        offset = (tf * a.steps) - round(tf * a.steps)
        peaks = []
        for j in range(nf):
            ax = axes[row, j]
            pc = PolyCollection(polys, array=vals[j], cmap="RdBu_r", edgecolors="face",
                                linewidths=0.2)
            pc.set_clim(-vmax[j], vmax[j])
            ax.add_collection(pc)
            ax.autoscale_view()
            ax.set_aspect("equal")
            i = int(np.argmax(np.abs(vals[j])))
            peaks.append((vals[j][i], polys[i].mean(axis=0)))
            if row == 0:
                ax.set_title(titles[j])
            if j == 0:
                ax.set_ylabel(f"t f = {a.cycle - 1} + {k}/8\n"
                              f"beta {beta:+.1f} ({half})", fontsize=8)
            if row == 7:
                fig.colorbar(pc, ax=axes[:, j], orientation="horizontal", fraction=0.02,
                             pad=0.03, label="Pa")
        means = [np.abs(x).mean() for x in vals]
        print(f"{k}  {t:.6f}  {offset:+.1e}  {beta:+6.1f} {half:6s} " + "  ".join(
            f"{p:+8.2f} at ({c[0] * 1e3:.0f}, {c[1] * 1e3:.0f}) mm, mean |.| {m:6.2f}"
            for (p, c), m in zip(peaks, means)))
    for ax in axes[7]:
        ax.set_xlabel("spanwise (m)")
    fig.suptitle(f"{os.path.basename(os.path.normpath(a.run_dir))}: Delta p = p_u - p_l "
                 f"at the eight stroke positions of cycle {a.cycle} (leading edge up)",
                 fontsize=9)
    fig.savefig(a.png, dpi=110, bbox_inches="tight")
    print("wrote", a.png)


if __name__ == "__main__":
    main()
