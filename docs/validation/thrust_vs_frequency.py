#!/usr/bin/python3
"""The seed's Fig. 11: cycle-mean thrust of the MAV wing in hover against the flapping
frequency, by repeated `alula run --set /constants/f=F` (one run per frequency).

    /usr/bin/python3 docs/validation/thrust_vs_frequency.py OUT_DIR \
        [--config configs/mav_wing/hover_uvlm.json] [--frequencies 6 8 10 11 12 14] \
        [--cycles 3] [--jobs 1] [--set /ptr=value ...] [--plot PNG] [--label NAME]
    /usr/bin/python3 docs/validation/thrust_vs_frequency.py --plot-only PNG \
        [--cycles=1,3] DIR1 [DIR2 ...]

Each frequency runs into OUT_DIR/f_<F>/ (skipped when its summary.json says "ok": a
re-run resumes a study), then OUT_DIR/thrust_vs_frequency.csv gets one row per
frequency: the mean thrust of every cycle (the difference of the `air_impulse` probe's
y column over the cycle, times f: the integral over the accepted steps, not the output
rows), the change of the last cycle from the one before, the mean lift of the last
cycle, and the run's IDA steps and wall time. T / f^2 is printed beside it: for a rigid
wing it is constant (similarity: with the kinematics fixed in t f and the wake core's
growth viscosity proportional to f, as the configs' nu_wake is, every velocity scales
with f and the loads with f^2), so what a flexible wing does to it is
the structure's (its natural frequencies are fixed in t, not in t f).
The alula binary is build/bin/alula (or $ALULA).
"""
import argparse
import concurrent.futures
import csv
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def run_one(alula, config, out, f, cycles, sets):
    summary = os.path.join(out, "summary.json")
    if os.path.exists(summary):
        with open(summary) as fh:
            if json.load(fh).get("status") == "ok":
                return out, 0.0, "skipped (done)"
    cmd = [alula, "run", config, "-o", out, "--threads", "1", "--set",
           f"/constants/f={f}", "--set", f"/constants/cycles={cycles}"]
    for s in sets:
        cmd += ["--set", s]
    start = time.monotonic()
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - start
    if r.returncode == 0:
        return out, wall, "ok"
    last = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
    return out, wall, f"failed (exit {r.returncode}): {last}"


def cycle_means(run_dir, f, cycles):
    with open(os.path.join(run_dir, "probes.csv")) as fh:
        rows = list(csv.DictReader(fh))
    t = [float(r["t"]) for r in rows]

    def at(column, time_):
        k = min(range(len(t)), key=lambda i: abs(t[i] - time_))
        if abs(t[k] - time_) > 1e-9 * (1 + abs(time_)):
            raise SystemExit(f"{run_dir}: no output row at t = {time_} (nearest {t[k]})")
        return float(rows[k][column])

    thrust = [(at("air_impulse_y", (k + 1) / f) - at("air_impulse_y", k / f)) * f
              for k in range(cycles)]
    lift = (at("air_impulse_z", cycles / f) - at("air_impulse_z", (cycles - 1) / f)) * f
    return thrust, lift


def table(out_dir, freqs, cycles):
    rows = []
    for f in freqs:
        d = os.path.join(out_dir, f"f_{f:g}")
        with open(os.path.join(d, "summary.json")) as fh:
            s = json.load(fh)
        if s.get("status") != "ok":
            rows.append({"f": f, "status": s.get("status"), "message": s.get("message")})
            continue
        thrust, lift = cycle_means(d, f, cycles)
        change = (thrust[-1] - thrust[-2]) / thrust[-2] if cycles > 1 else float("nan")
        rows.append({"f": f, "status": "ok", "thrust_last": thrust[-1],
                     "change_from_previous": change, "lift_last": lift,
                     "thrust_over_f2": thrust[-1] / f**2,
                     "cycle_means": " ".join(f"{x:.6g}" for x in thrust),
                     "steps": s["statistics"]["steps"],
                     "wall_s": s.get("wall_time_s", "")})
    return rows


def plot(png, dirs, labels, cycles=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for d, label in zip(dirs, labels):
        with open(os.path.join(d, "thrust_vs_frequency.csv")) as fh:
            rows = [r for r in csv.DictReader(fh) if r["status"] == "ok"]
        f = [float(r["f"]) for r in rows]
        means = [[float(x) for x in r["cycle_means"].split()] for r in rows]
        for c in cycles or [len(means[0])]:
            if c > min(len(m) for m in means):
                continue  # a study with fewer cycles
            T = [1e3 * m[c - 1] for m in means]
            ax.plot(f, T, "o-", label=f"{label}, cycle {c}")
    ax.set_xlabel("flapping frequency f (Hz)")
    ax.set_ylabel("cycle-mean thrust (mN)")
    ax.set_title("MAV wing in hover: cycle-mean thrust against frequency (Fig. 11)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print("wrote", png)


def main():
    if len(sys.argv) > 2 and sys.argv[1] == "--plot-only":
        cycles = None
        args = sys.argv[3:]
        if args and args[0].startswith("--cycles="):
            cycles = [int(c) for c in args[0].split("=", 1)[1].split(",")]
            args = args[1:]
        dirs = args
        labels = []
        for d in dirs:
            name = os.path.join(d, "label.txt")
            labels.append(open(name).read().strip() if os.path.exists(name)
                          else os.path.basename(d))
        plot(sys.argv[2], dirs, labels, cycles)
        return
    a = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("out")
    a.add_argument("--config", default=os.path.join(ROOT, "configs/mav_wing/hover_uvlm.json"))
    a.add_argument("--frequencies", type=float, nargs="+", default=[6, 8, 10, 11, 12, 14])
    a.add_argument("--cycles", type=int, default=3)
    a.add_argument("--jobs", type=int, default=1)
    a.add_argument("--set", action="append", default=[], dest="sets")
    a.add_argument("--plot")
    a.add_argument("--label")
    o = a.parse_args()
    alula = os.environ.get("ALULA", os.path.join(ROOT, "build/bin/alula"))
    os.makedirs(o.out, exist_ok=True)
    with open(os.path.join(o.out, "label.txt"), "w") as fh:
        fh.write((o.label or os.path.basename(o.config)) + "\n")
    with concurrent.futures.ThreadPoolExecutor(max_workers=o.jobs) as pool:
        futures = [pool.submit(run_one, alula, o.config, os.path.join(o.out, f"f_{f:g}"),
                               f, o.cycles, o.sets) for f in o.frequencies]
        for fut in concurrent.futures.as_completed(futures):
            d, cpu, msg = fut.result()
            print(f"{d}: {msg}" + (f", {cpu:.1f} s wall" if cpu > 0 else ""), flush=True)
    rows = table(o.out, o.frequencies, o.cycles)
    keys = ["f", "status", "thrust_last", "change_from_previous", "lift_last",
            "thrust_over_f2", "cycle_means", "steps", "wall_s", "message"]
    with open(os.path.join(o.out, "thrust_vs_frequency.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)
    print(f"{'f (Hz)':>7} {'T last (N)':>11} {'change':>8} {'L last (N)':>11} "
          f"{'T/f^2':>10}  cycle means")
    for r in rows:
        if r["status"] != "ok":
            print(f"{r['f']:7g} {r['status']}: {r.get('message')}")
            continue
        print(f"{r['f']:7g} {r['thrust_last']:11.5f} {100 * r['change_from_previous']:7.2f}% "
              f"{r['lift_last']:11.5f} {r['thrust_over_f2']:10.3e}  {r['cycle_means']}")
    if o.plot:
        plot(o.plot, [o.out], [o.label or os.path.basename(o.config)])


if __name__ == "__main__":
    main()
