#!/usr/bin/env python3
"""How cost grows: CPU time against the size of the model and against simulated time,
for docs/performance.md ("How cost grows").

Two steps, so that the runs (long) and the plot (instant) are separate:

    # run a series through `alula run` (--threads 1, median of --repeat runs) into JSON
    python3 bench/end_to_end/plot_scaling.py run sze36 --sizes 8,16,24,32,40
    python3 bench/end_to_end/plot_scaling.py run case4_mesh --sizes 16x6,24x9,32x12
    python3 bench/end_to_end/plot_scaling.py run case4_time --cycles 0.25,0.5,1,2
    # plot one or more series files (e.g. before and after a change: one line each)
    /usr/bin/python3 bench/end_to_end/plot_scaling.py plot \\
        bench/results/scaling_sze36_<date>.json ... --png docs/performance_scaling.png

Series:
  sze36       Sze 3.6 (configs/sze2004/sze36_40x40.json) on n x n meshes, the whole
              arc-length path: cost against unknowns for a static path of fixed shape.
  case4_mesh  Case 4 at 5 Hz (configs/flap_plate/case4_5hz_16x6.json) on nx x ny meshes
              over --cycles (default 0.25) of simulated time. The clamp patch is the
              config's x <= 5 mm, y <= 4.5 mm from the corner: the nodes inside it
              depend on the mesh (16x6: 2 x 2, 24x9: 2 x 2, 32x12: 3 x 3).
  case4_time  Case 4 at 5 Hz on 16x6 over --cycles: cost against simulated time.

The running half needs only the standard library (any python3); plotting needs
matplotlib (/usr/bin/python3 on this machine). Every point records the CPU and wall
times of every run, the unknowns and nonzeros summary.json reports, the nodes, the
solver's counts and the load averages.
"""

import argparse
import datetime
import json
import math
import os
import shutil
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True
import run as bench  # noqa: E402


def sze36_point(size):
    n = int(size)
    return ("configs/sze2004/sze36_40x40.json",
            [f"/constants/n={n}", f"/contributions/1/node=cyl.{n}.{n}",
             f"/output/probes/0/node=cyl.{n}.{n}", f"/output/probes/1/node=cyl.{n}.0"])


def case4_point(size, cycles):
    nx, ny = (int(v) for v in size.split("x"))
    # probes 1-3 are at the free corner (plate.nx.0)
    return ("configs/flap_plate/case4_5hz_16x6.json",
            [f"/constants/nx={nx}", f"/constants/ny={ny}", f"/constants/cycles={cycles}",
             "/output/vtu=false"] +
            [f"/output/probes/{i}/node=plate.{nx}.0" for i in (1, 2, 3)])


def points_of(a):
    if a.series == "sze36":
        return [(s, *sze36_point(s)) for s in (a.sizes or "8,16,24,32,40").split(",")]
    if a.series == "case4_mesh":
        c = a.cycles or "0.25"
        if "," in c:
            raise SystemExit("case4_mesh takes one --cycles value")
        return [(s, *case4_point(s, c))
                for s in (a.sizes or "16x6,24x9,32x12").split(",")]
    if a.series == "case4_time":
        size = a.sizes or "16x6"
        return [(c, *case4_point(size, c)) for c in (a.cycles or "0.25,0.5,1,2").split(",")]
    raise SystemExit(f"unknown series {a.series}")


def run_series(a):
    alula = os.path.abspath(a.alula)
    keep = tempfile.mkdtemp(prefix="alula_scaling_")
    series = {
        "format": "alula-bench-scaling 1",
        "series": a.series,
        "label": a.label or a.series,
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "command": [sys.executable] + sys.argv,
        "machine": bench.machine_description(),
        "binary": bench.binary_description(alula),
        "repeat": a.repeat,
        "threads": a.threads,
        "points": [],
    }
    out = a.out or os.path.join(
        bench.ROOT, "bench", "results",
        f"scaling_{a.series}_{datetime.date.today().isoformat()}.json")
    try:
        for name, config, overrides in points_of(a):
            runs = []
            for k in range(a.repeat):
                d = os.path.join(keep, f"{name}_{k}")
                print(f"[scaling] {a.series} {name} run {k + 1}/{a.repeat}", file=sys.stderr,
                      flush=True)
                r = bench.run_once(alula, os.path.join(a.root, config), overrides,
                                   a.threads, d)
                summary = r.pop("summary") or {}
                r["counts"] = bench.counts_of(summary)
                r["nodes"] = summary.get("model", {}).get("nodes")
                if summary.get("analysis") == "dynamic":
                    r["t_end"] = bench.read_probes(d)["t"][-1] if r["exit_code"] == 0 else None
                print(f"[scaling]   cpu {r['cpu_s']:.2f} s, wall {r['wall_s']:.2f} s, "
                      f"unknowns {r['counts'].get('unknowns')}, exit {r['exit_code']}",
                      file=sys.stderr, flush=True)
                shutil.rmtree(d, ignore_errors=True)
                runs.append(r)
            good = [r for r in runs if r["exit_code"] == 0 and r["counts"].get("status") == "ok"]
            last = good[-1] if good else runs[-1]
            series["points"].append({
                "name": name,
                "config": config,
                "overrides": overrides,
                "runs_ok": len(good),
                "median_cpu_s": bench.median_or_none([r["cpu_s"] for r in good]),
                "median_wall_s": bench.median_or_none([r["wall_s"] for r in good]),
                "cpu_s": [r["cpu_s"] for r in runs],
                "wall_s": [r["wall_s"] for r in runs],
                "unknowns": last["counts"].get("unknowns"),
                "nonzeros": last["counts"].get("nonzeros"),
                "nodes": last.get("nodes"),
                "node_dofs": 6 * last["nodes"] if last.get("nodes") else None,
                "t_end": last.get("t_end"),
                "counts": last["counts"],
                "load_average_before": [r["load_average_before"] for r in runs],
                "load_average_after": [r["load_average_after"] for r in runs],
            })
            os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
            with open(out + ".tmp", "w") as f:
                json.dump(series, f, indent=1)
                f.write("\n")
            os.replace(out + ".tmp", out)
    finally:
        shutil.rmtree(keep, ignore_errors=True)
    print(f"[scaling] wrote {out}", file=sys.stderr)
    print_series(series)
    return 0


def power_law(xs, ys):
    """Least-squares exponent b and factor a of y = a x^b (in logarithms)."""
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = statistics.fmean(lx), statistics.fmean(ly)
    sxx = sum((v - mx) ** 2 for v in lx)
    if len(xs) < 2 or sxx == 0:
        return None, None
    b = sum((u - mx) * (v - my) for u, v in zip(lx, ly)) / sxx
    return b, math.exp(my - b * mx)


def abscissa(series, x_kind):
    if series["series"] == "case4_time":
        return "t_end", "simulated time (s)"
    if x_kind == "node_dofs":
        return "node_dofs", "node unknowns (6 per node)"
    return "unknowns", "unknowns (summary.json: the system IDA/Newton solves)"


def print_series(series, x_kind="unknowns"):
    key, label = abscissa(series, x_kind)
    pts = [p for p in series["points"] if p["median_cpu_s"] and p.get(key)]
    print(f"{series['label']} ({series['series']}): CPU against {label}")
    print("| point | unknowns | nonzeros | steps | Newton | Jacobians | CPU (s) | wall (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for p in series["points"]:
        c = p["counts"]
        print(f"| {p['name']} | {p['unknowns']} | {p['nonzeros']} | "
              f"{c.get('load_steps', c.get('steps'))} | {c.get('newton_iterations')} | "
              f"{c.get('jacobian_evaluations')} | {bench._fmt(p['median_cpu_s'])} | "
              f"{bench._fmt(p['median_wall_s'])} |")
    xs, ys = [p[key] for p in pts], [p["median_cpu_s"] for p in pts]
    if series["series"] == "case4_time":
        f0, rate = linear_fit(xs, ys)
        if rate is not None:
            print(f"CPU = {f0:.3g} s + {rate:.3g} s per simulated s over {len(pts)} points")
    else:
        b, _ = power_law(xs, ys)
        if b is not None:
            print(f"CPU ~ x^{b:.2f} over {len(pts)} points")
    for p in series["points"]:
        if p["median_cpu_s"] is None:
            print(f"{p['name']}: failed ({p['counts'].get('reason', 'see the runs')})")


def linear_fit(xs, ys):
    """Least-squares y = a + b x: a the fixed cost (start, setup), b the cost per unit."""
    if len(xs) < 2:
        return None, None
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    sxx = sum((v - mx) ** 2 for v in xs)
    if sxx == 0:
        return None, None
    b = sum((u - mx) * (v - my) for u, v in zip(xs, ys)) / sxx
    return my - b * mx, b


def plot(a):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import ScalarFormatter

    files = []
    for name in a.files:
        with open(name) as f:
            files.append(json.load(f))
    mesh = [s for s in files if s["series"] != "case4_time"]
    time_ = [s for s in files if s["series"] == "case4_time"]
    panels = [g for g in (mesh, time_) if g]
    fig, axes = plt.subplots(1, len(panels), figsize=(6.0 * len(panels), 4.5),
                             squeeze=False)
    for ax, group in zip(axes[0], panels):
        in_time = group is time_
        for s in group:
            key, label = abscissa(s, a.x)
            pts = [p for p in s["points"] if p["median_cpu_s"] and p.get(key)]
            xs = [p[key] for p in pts]
            ys = [p["median_cpu_s"] for p in pts]
            if in_time:  # cost = start-up + rate * simulated time: linear axes
                f0, rate = linear_fit(xs, ys)
                name = s["label"] + (f" ({f0:.3g} s + {rate:.3g} s CPU per simulated s)"
                                     if rate is not None else "")
                line, = ax.plot(xs, ys, "o-", label=name)
            else:  # cost = factor * size^slope: logarithmic axes
                b, _ = power_law(xs, ys)
                name = s["label"] + (f" (slope {b:.2f})" if b is not None else "")
                line, = ax.loglog(xs, ys, "o-", label=name)
            for p in pts:  # every run, so the spread on a shared machine shows
                ax.plot([p[key]] * len(p["cpu_s"]), p["cpu_s"], ".",
                        color=line.get_color(), alpha=0.4)
                ax.annotate(p["name"], (p[key], p["median_cpu_s"]), fontsize=7,
                            textcoords="offset points", xytext=(4, -10))
            for p in s["points"]:  # failed points: where they stopped, marked
                if p["median_cpu_s"] is None and p.get("cpu_s") and (
                        in_time or p.get(key)):
                    x = p.get(key) or 0.0
                    ax.plot([x], [statistics.median(p["cpu_s"])], "x",
                            color=line.get_color(), markersize=9)
                    ax.annotate(f"{p['name']} failed", (x, statistics.median(p["cpu_s"])),
                                fontsize=7, textcoords="offset points", xytext=(4, 4))
        ax.set_xlabel(label)
        ax.set_ylabel("CPU time (s), --threads 1, median")
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_major_formatter(ScalarFormatter())
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    png = a.png or os.path.splitext(a.files[0])[0] + ".png"
    fig.savefig(png, dpi=120)
    print(f"wrote {png}")
    for s in files:
        print_series(s, a.x)
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    r = sub.add_parser("run", help="run a series into a JSON file")
    r.add_argument("series", choices=["sze36", "case4_mesh", "case4_time"])
    r.add_argument("--sizes", default=None, help="sze36: n,n,...; case4: NXxNY,...")
    r.add_argument("--cycles", default=None, help="case4: simulated cycles (list for "
                                                  "case4_time)")
    r.add_argument("--alula", default=os.path.join(bench.ROOT, "build", "bin", "alula"))
    r.add_argument("--root", default=bench.ROOT)
    r.add_argument("--repeat", type=int, default=3)
    r.add_argument("--threads", default="1")
    r.add_argument("--label", default=None, help="legend label (e.g. the commit)")
    r.add_argument("--out", default=None,
                   help="default bench/results/scaling_<series>_<date>.json")
    p = sub.add_parser("plot", help="plot series files")
    p.add_argument("files", nargs="+")
    p.add_argument("--png", default=None)
    p.add_argument("--x", choices=["unknowns", "node_dofs"], default="unknowns")
    a = ap.parse_args(argv)
    if a.what == "run":
        a.threads = a.threads if a.threads == "auto" else int(a.threads)
        return run_series(a)
    return plot(a)


if __name__ == "__main__":
    sys.exit(main())
