#!/usr/bin/python3
"""Cost of one uvlm loads evaluation and one wake advance against the steps taken, with
the wake truncated at 40 rows and without truncation (200 rows), 4 x 16 lattice, free
wake, one thread.

    build/bench/bench_biot_savart --benchmark_filter='^cost/' \\
        --benchmark_out=cost.json --benchmark_out_format=json
    plot_uvlm_cost.py cost.json docs/validation/uvlm_cost.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, out):
    runs = json.load(open(src))["benchmarks"]
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for what, style in (("loads", "-o"), ("advance", "-s")):
        for rows, colour in ((40, "C0"), (200, "C1")):
            pts = []
            for r in runs:
                name = r["name"].split("/")
                if name[1] == what and int(name[4]) == rows:
                    pts.append((int(name[5]), r["real_time"]))
            pts.sort()
            label = f"{what}, " + ("truncated at 40 rows" if rows == 40 else "no truncation")
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, color=colour,
                    label=label, mfc="none" if what == "advance" else colour)
    ax.axvline(40, color="k", lw=0.6, ls=":")
    ax.set_xlabel("aerodynamic steps taken (wake rows shed)")
    ax.set_ylabel("time per call (ms, one thread)")
    ax.set_title("uvlm, 4 x 16 lattice, free wake")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
