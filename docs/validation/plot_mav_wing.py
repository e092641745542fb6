#!/usr/bin/python3
"""Figures of the MAV wing under pure drag loads (configs/mav_wing/structure_drag.json).

    plot_mav_wing.py <drag run dir> <eigen run dir> <figure dir>

(the output directories of structure_drag.json and structure_eigen.json) writes
  mav_wing_modes.png       the first four mode shapes;
  mav_wing_half_cycle.png  the wing at eleven instants of the down stroke (t f = 0 to
                           0.5), like the seed's Fig. 8, from the VTU series;
  mav_wing_root_loads.png  the force and moment at the flap hinge over the cycle, in
                           the flapping (hinge) frame, and the pitch angle.

The VTU files are Alula's (appended raw data, UInt64 block headers, little endian);
this reader handles only that layout.
"""
import csv
import re
import struct
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection  # noqa: E402

VTK_POLY_LINE, VTK_QUAD = 4, 9
STROKE_DEG = 40.0  # the config's A
TYPES = {"Float64": ("d", 8), "Int64": ("q", 8), "UInt8": ("B", 1)}


def read_vtu(path):
    """Points (n, 3), connectivity, offsets and cell types of one VTU file."""
    data = Path(path).read_bytes()
    start = data.index(b"<AppendedData")
    raw = data[data.index(b"_", start) + 1:]
    header = data[:start].decode() + "</VTKFile>"
    header = re.sub(r"<\?xml[^>]*\?>", "", header)
    root = ET.fromstring(header)
    arrays = {}
    for a in root.iter("DataArray"):
        code, size = TYPES[a.get("type")]
        off = int(a.get("offset"))
        (nbytes,) = struct.unpack_from("<Q", raw, off)
        values = struct.unpack_from("<%d%s" % (nbytes // size, code), raw, off + 8)
        arrays[a.get("Name") or "Points"] = np.array(values)
    return (arrays["Points"].reshape(-1, 3), arrays["connectivity"].astype(int),
            arrays["offsets"].astype(int), arrays["types"].astype(int))


def read_pvd(path):
    root = ET.parse(path).getroot()
    return [(float(d.get("timestep")), Path(path).parent / d.get("file"))
            for d in root.iter("DataSet")]


def cells(points, conn, offsets, types, kind):
    out, begin = [], 0
    for end, t in zip(offsets, types):
        if t == kind:
            out.append(points[conn[begin:end]])
        begin = end
    return out


def read_probes(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def rotation(v):
    """Rotation matrix of a rotation vector."""
    t = np.linalg.norm(v)
    if t < 1e-14:
        return np.eye(3)
    k = v / t
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K


def log(R):
    """Rotation vector of a rotation matrix (angle below pi)."""
    t = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w * (0.5 if t < 1e-8 else t / (2 * np.sin(t)))


def half_cycle(run, figdir, f):
    shells = read_pvd(run / "shell4.pvd")
    beams = dict(read_pvd(run / "beam3.pvd"))
    wanted = [0.05 * k for k in range(11)]
    frames = [min(shells, key=lambda s: abs(s[0] * f - w)) for w in wanted]
    fig = plt.figure(figsize=(9, 7))
    ax = fig.add_subplot(projection="3d")
    cmap = plt.get_cmap("viridis")
    for k, (t, file) in enumerate(frames):
        colour = cmap(k / (len(frames) - 1))
        pts, conn, off, types = read_vtu(file)
        quads = cells(pts * 1e3, conn, off, types, VTK_QUAD)
        ax.add_collection3d(Poly3DCollection(quads, facecolor=colour, alpha=0.35,
                                             edgecolor=colour, linewidth=0.2))
        bpts, bconn, boff, btypes = read_vtu(beams[t])
        lines = cells(bpts * 1e3, bconn, boff, btypes, VTK_POLY_LINE)
        ax.add_collection3d(Line3DCollection(lines, colors="k", linewidths=0.8))
        tip = bpts[np.argmax(np.linalg.norm(bpts, axis=1))] * 1e3
        ax.text(*tip, " %.2f" % (t * f), fontsize=7)
    ax.set_xlim(0, 170)
    ax.set_ylim(-120, 50)
    ax.set_zlim(-120, 120)
    ax.set_box_aspect((170, 170, 240))
    ax.set_xlabel("x, span [mm]")
    ax.set_ylabel("y, chord [mm]")
    ax.set_zlabel("z [mm]")
    ax.view_init(elev=12, azim=-60)
    ax.set_title("Down stroke under pure drag loads, t f = 0 (top) to 0.5 (bottom)")
    fig.tight_layout()
    fig.savefig(figdir / "mav_wing_half_cycle.png", dpi=130)


def root_loads(run, figdir):
    p = read_probes(run / "probes.csv")
    cyc = p["cycles"]
    fig, axs = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    # Raw output rows (thin) and their running mean over 1/20 cycle (thick): the
    # loads carry fast oscillations of the film and the stiff spar root after the film
    # snaps through near the bottom of the stroke.
    window = max(1, int(round(0.05 / (cyc[1] - cyc[0]))))
    kernel = np.ones(window) / window

    def smooth(y):
        return np.convolve(np.pad(y, window // 2, mode="edge"), kernel, mode="valid")[
            :len(y)]

    for c, colour in zip("xyz", ("tab:blue", "tab:orange", "tab:green")):
        F, M = p["root_force_" + c], p["root_moment_" + c] * 1e3
        axs[0].plot(cyc, F, color=colour, linewidth=0.5, alpha=0.5)
        axs[0].plot(cyc, smooth(F), color=colour, label="F" + c)
        axs[1].plot(cyc, M, color=colour, linewidth=0.5, alpha=0.5)
        axs[1].plot(cyc, smooth(M), color=colour, label="M" + c)
    # Pitch: the root's rotation relative to the hinge node, a rotation about the spar
    # axis, which is (cos A, 0, sin A) in the hinge frame (the model is built at the
    # top of the stroke, A = 40 deg).
    a = np.radians(STROKE_DEG)
    axis = np.array([np.cos(a), 0.0, np.sin(a)])
    pitch = []
    for i in range(len(cyc)):
        Rh = rotation(np.array([p["hinge_rotation_" + c][i] for c in "xyz"]))
        Rr = rotation(np.array([p["root_rotation_" + c][i] for c in "xyz"]))
        pitch.append(np.degrees(log(Rh.T @ Rr) @ axis))
    axs[2].plot(cyc, pitch)
    axs[0].set_ylabel("root force [N]")
    axs[1].set_ylabel("root moment [N mm]")
    axs[2].set_ylabel("pitch [deg]")
    axs[2].set_xlabel("t f")
    for a in axs[:2]:
        a.legend(loc="upper right", fontsize=8)
    for a in axs:
        a.grid(alpha=0.3)
    axs[0].set_title("Loads at the flap hinge (hinge frame) under pure drag")
    fig.tight_layout()
    fig.savefig(figdir / "mav_wing_root_loads.png", dpi=130)


def modes(run, figdir, count=4):
    shells, beams = read_pvd(run / "shell4.pvd"), dict(read_pvd(run / "beam3.pvd"))
    freqs = read_probes(run / "eigen.csv")["frequency_hz"]
    fig = plt.figure(figsize=(11, 8))
    for k, (mode, file) in enumerate(shells[:count]):
        ax = fig.add_subplot(2, 2, k + 1, projection="3d")
        pts, conn, off, types = read_vtu(file)
        bpts, bconn, boff, btypes = read_vtu(beams[mode])
        ax.add_collection3d(Poly3DCollection(
            cells(pts * 1e3, conn, off, types, VTK_QUAD), facecolor="tab:blue",
            alpha=0.4, edgecolor="tab:blue", linewidth=0.2))
        ax.add_collection3d(Line3DCollection(
            cells(bpts * 1e3, bconn, boff, btypes, VTK_POLY_LINE), colors="k",
            linewidths=0.8))
        ax.set_xlim(0, 170)
        ax.set_ylim(-100, 20)
        ax.set_zlim(-20, 140)
        ax.set_box_aspect((170, 120, 160))
        ax.view_init(elev=20, azim=-70)
        ax.set_title("mode %d: %.2f Hz" % (int(mode), freqs[k]), fontsize=10)
    fig.suptitle("First modes of the wing on its hinge (shapes scaled to a tenth of "
                 "the model size)")
    fig.tight_layout()
    fig.savefig(figdir / "mav_wing_modes.png", dpi=120)


def main():
    run, eigen, figdir = Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3])
    f = 1.0 / read_probes(run / "probes.csv")["t"][-1]
    modes(eigen, figdir)
    half_cycle(run, figdir, f)
    root_loads(run, figdir)


if __name__ == "__main__":
    main()
