#!/usr/bin/env python3
"""End-to-end benchmark of issue 18: the cases of its table through `alula run`, as a
user runs them, with CPU time, wall time, peak memory, the solver's counts from
summary.json and each case's accuracy figure (bench/end_to_end/cases.py), written to
bench/results/<YYYY-MM-DD>.json with a description of the machine and the binary.

    python3 bench/end_to_end/run.py                       # every case, 5 runs, --threads 1
    python3 bench/end_to_end/run.py --cases sze31 --repeat 3 --threads 1,2 --table
    python3 bench/end_to_end/run.py --quick --repeat 1    # smoke run: short variants
    python3 bench/end_to_end/run.py --from bench/results/2026-12-18.json   # the table

Standard library only (no numpy: not every python3 has it). The CPU time is the
child's user + system time from os.wait4's rusage, the peak memory its ru_maxrss; the
machine is shared, so read the CPU time and the load averages recorded beside it.
"""

import argparse
import csv
import datetime
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import cases as cases_module  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))

# summary.json statistics reported per run (the rest of the object is kept whole in
# the case's "statistics" of its last run).
STATIC_COUNTS = ["load_steps", "newton_iterations", "jacobian_evaluations",
                 "factorizations", "cutbacks", "residual_evaluations", "unknowns",
                 "nonzeros"]
DYNAMIC_COUNTS = ["steps", "newton_iterations", "jacobian_evaluations",
                  "linear_solver_setups", "convergence_failures", "error_test_failures",
                  "recoverable_failures", "residual_evaluations", "unknowns", "nonzeros"]


# ---------------------------------------------------------------------------------
# What ran where.


def _read(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return ""


def _command(args, cwd=None, strip=True):
    try:
        r = subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=30)
        if r.returncode != 0:
            return None
        return r.stdout.strip() if strip else r.stdout.rstrip("\n")
    except (OSError, subprocess.SubprocessError):
        return None


def machine_description():
    cpu = None
    for line in _read("/proc/cpuinfo").splitlines():
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
    mem_kb = None
    for line in _read("/proc/meminfo").splitlines():
        if line.startswith("MemTotal:"):
            mem_kb = int(line.split()[1])
    u = platform.uname()
    return {
        "hostname": u.node,
        "cpu_model": cpu,
        "cores": os.cpu_count(),
        "cores_available": len(os.sched_getaffinity(0)),
        "memory_GiB": round(mem_kb / 1048576, 2) if mem_kb else None,
        "kernel": f"{u.system} {u.release} {u.version}",
        "machine": u.machine,
        "python": sys.version.split()[0],
        "load_average_at_start": list(os.getloadavg()),
        "env": {k: os.environ[k] for k in ("OMP_NUM_THREADS", "OMP_WAIT_POLICY")
                if k in os.environ},
    }


def binary_description(alula):
    """The binary's version, compiler (its .comment section, the build tree's
    CMakeCache) and the git commit of the tree it was built in (the build directory's
    parent), with whether that tree had uncommitted changes."""
    alula = os.path.abspath(alula)
    d = {"path": alula, "version": _command([alula, "--version"])}
    try:
        d["modified"] = datetime.datetime.fromtimestamp(
            os.path.getmtime(alula), datetime.timezone.utc).isoformat(timespec="seconds")
    except OSError:
        pass
    comment = _command(["readelf", "-p", ".comment", alula])
    if comment:
        d["compiler"] = "; ".join(
            sorted({line.split("]", 1)[1].strip() for line in comment.splitlines()
                    if "]" in line}))
    build = os.path.dirname(os.path.dirname(alula))  # build/bin/alula -> build
    cache = _read(os.path.join(build, "CMakeCache.txt"))
    for key in ("CMAKE_BUILD_TYPE", "CMAKE_CXX_COMPILER", "CMAKE_CXX_FLAGS",
                "CMAKE_CXX_FLAGS_RELEASE"):
        for line in cache.splitlines():
            if line.startswith(key + ":"):
                d[key] = line.split("=", 1)[1]
    source = None
    for line in cache.splitlines():
        if line.startswith("CMAKE_HOME_DIRECTORY:") or line.startswith(
                "Alula_SOURCE_DIR:"):
            source = line.split("=", 1)[1]
            break
    source = source or os.path.dirname(build)
    d["source_tree"] = source
    d["git_commit"] = _command(["git", "rev-parse", "HEAD"], cwd=source)
    d["git_describe"] = _command(["git", "log", "-1", "--format=%h %cI %s"], cwd=source)
    status = _command(["git", "status", "--porcelain", "--untracked-files=no"],
                      cwd=source, strip=False)  # "XY path": the leading blank counts
    d["git_dirty"] = None if status is None else bool(status)
    if status:
        d["git_modified_files"] = [s[3:] for s in status.splitlines()]
    return d


# ---------------------------------------------------------------------------------
# One run.


def read_probes(directory):
    with open(os.path.join(directory, "probes.csv"), newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    cols = {h: [] for h in header}
    for row in data:
        for h, v in zip(header, row):
            cols[h].append(float(v))
    return cols


def run_once(alula, config, overrides, threads, out, timeout=None):
    """`alula run CONFIG -o OUT [--threads N] --set ...`; wall time around the child,
    its CPU time and peak memory from wait4."""
    args = [alula, "run", config, "-o", out]
    env = dict(os.environ)
    if threads != "auto":
        args += ["--threads", str(threads)]
    else:
        env.pop("OMP_NUM_THREADS", None)  # the kernel's automatic choice
    for o in overrides:
        args += ["--set", o]
    os.makedirs(out, exist_ok=True)
    log = os.path.join(out, "bench_stderr.txt")
    load_before = list(os.getloadavg())
    with open(log, "w") as err, open(os.devnull, "w") as devnull:
        t0 = time.monotonic()
        p = subprocess.Popen(args, stdout=devnull, stderr=err, env=env)
        timed_out = False
        if timeout:
            deadline = t0 + timeout
            while True:
                pid, status, ru = os.wait4(p.pid, os.WNOHANG)
                if pid:
                    break
                if time.monotonic() > deadline:
                    p.kill()
                    timed_out = True
                    pid, status, ru = os.wait4(p.pid, 0)
                    break
                time.sleep(0.05)
        else:
            pid, status, ru = os.wait4(p.pid, 0)
        wall = time.monotonic() - t0
        p.returncode = os.waitstatus_to_exitcode(status)  # reaped here, not by Popen
    r = {
        "command": args,
        "exit_code": p.returncode,
        "timed_out": timed_out,
        "wall_s": wall,
        "cpu_s": ru.ru_utime + ru.ru_stime,
        "user_s": ru.ru_utime,
        "sys_s": ru.ru_stime,
        "peak_rss_MiB": ru.ru_maxrss / 1024.0,  # Linux: kilobytes
        "minor_faults": ru.ru_minflt,
        "major_faults": ru.ru_majflt,
        "load_average_before": load_before,
        "load_average_after": list(os.getloadavg()),
    }
    try:
        with open(os.path.join(out, "summary.json")) as f:
            r["summary"] = json.load(f)
    except (OSError, ValueError):
        r["summary"] = None
    if p.returncode != 0:
        with open(log) as f:
            r["stderr_tail"] = f.read()[-2000:]
    return r


def counts_of(summary):
    if not summary:
        return {}
    st = summary.get("statistics", {})
    keys = STATIC_COUNTS if summary.get("analysis") == "static" else DYNAMIC_COUNTS
    c = {k: st[k] for k in keys if k in st}
    for k in ("step_size_set_by", "newton_matrix_rcond", "last_step", "last_order"):
        if k in st:
            c[k] = st[k]
    c["kernel_wall_time_s"] = summary.get("wall_time_s")
    c["threads"] = summary.get("threads")
    c["threads_source"] = summary.get("threads_source")
    c["status"] = summary.get("status")
    if summary.get("status") != "ok":
        c["reason"] = summary.get("reason")
        c["where"] = summary.get("where")
    return c


def median_or_none(v):
    return statistics.median(v) if v else None


def bench_case(case, alula, threads_list, repeat, quick, timeout, keep, root):
    config = os.path.join(root, case["config"])
    overrides = list(case["overrides"]) + (list(case["quick"]) if quick else [])
    result = {
        "title": case["title"],
        "config": case["config"],
        "overrides": overrides,
        "quick": quick,
        "target_s": case["target_s"],
        "mbdyn": case["mbdyn"],
        "chrono": case["chrono"],
        "alula_issue": case["alula_issue"],
        "binary": None,  # filled by main (a merged file may mix binaries)
        "threads": {},
    }
    for threads in threads_list:
        runs = []
        for k in range(repeat):
            out = os.path.join(keep, f"{case['key']}_t{threads}_{k}")
            shutil.rmtree(out, ignore_errors=True)
            print(f"[bench] {case['key']} threads={threads} run {k + 1}/{repeat} ...",
                  file=sys.stderr, flush=True)
            r = run_once(alula, config, overrides, threads, out, timeout)
            ok = r["exit_code"] == 0 and r["summary"] and r["summary"].get("status") == "ok"
            r["counts"] = counts_of(r["summary"])
            if ok:
                try:
                    r["accuracy"] = case["accuracy"](read_probes(out), r["summary"], root,
                                                     quick)
                except (KeyError, ValueError, ZeroDivisionError, IndexError) as e:
                    r["accuracy"] = {"error": f"{type(e).__name__}: {e}"}
                if quick and "pass" in r["accuracy"]:
                    # a short variant cannot meet a full run's limits (four cycles, 197
                    # reference points, the whole path on the validated mesh)
                    r["accuracy"]["pass"] = None
                    r["accuracy"]["note"] = "quick variant: the test limits do not apply"
            print(f"[bench]   cpu {r['cpu_s']:.2f} s, wall {r['wall_s']:.2f} s, "
                  f"rss {r['peak_rss_MiB']:.0f} MiB, load {r['load_average_before'][0]:.2f}"
                  f" -> {r['load_average_after'][0]:.2f}, exit {r['exit_code']}"
                  + (f"; {r['accuracy'].get('summary', r['accuracy'])}"
                     if "accuracy" in r else ""), file=sys.stderr, flush=True)
            statistics_last = (r["summary"] or {}).get("statistics")
            r.pop("summary")
            runs.append(r)
        good = [r for r in runs if r["exit_code"] == 0 and r["counts"].get("status") == "ok"]
        accs = [json.dumps(r.get("accuracy"), sort_keys=True) for r in good]
        result["threads"][str(threads)] = {
            "runs_ok": len(good),
            "runs": runs,
            "median_cpu_s": median_or_none([r["cpu_s"] for r in good]),
            "median_wall_s": median_or_none([r["wall_s"] for r in good]),
            "median_peak_rss_MiB": median_or_none([r["peak_rss_MiB"] for r in good]),
            "cpu_s": [r["cpu_s"] for r in runs],
            "wall_s": [r["wall_s"] for r in runs],
            "counts": good[-1]["counts"] if good else {},
            "statistics": statistics_last,
            "accuracy": good[-1].get("accuracy") if good else None,
            # the solver is deterministic at a fixed thread count: a difference between
            # repeats is worth knowing about
            "accuracy_same_in_every_run": len(set(accs)) <= 1,
        }
    return result


# ---------------------------------------------------------------------------------
# The markdown table.


def _fmt(x, digits=3):
    if x is None:
        return "-"
    if x >= 100:
        return f"{x:.0f}"
    return f"{x:.{digits}g}"


def table(results):
    lines = [
        "| case | MBDyn 1.7.3 | Alula when filed | target (CPU) | ours, 1 thread: CPU "
        "(wall) | ours / target | other threads: CPU (wall) | steps, Newton, Jacobians, "
        "factorizations, conv./err. failures | accuracy | test limits held |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for key, r in results["cases"].items():
        th = r["threads"]
        one = th.get("1")
        ours = ratio = "-"
        if one and one["median_cpu_s"] is not None:
            ours = f"{_fmt(one['median_cpu_s'])} s ({_fmt(one['median_wall_s'])} s)"
            if not r.get("quick"):  # a short variant's time is not the case's
                ratio = f"{one['median_cpu_s'] / r['target_s']:.2g}"
        others = "; ".join(
            f"{t}: {_fmt(v['median_cpu_s'])} s ({_fmt(v['median_wall_s'])} s)"
            for t, v in th.items() if t != "1" and v["median_cpu_s"] is not None) or "-"
        failed = []
        for t, v in th.items():  # a failed run must show, not vanish into a median
            if v["runs_ok"] < len(v["runs"]):
                bad = [x for x in v["runs"]
                       if x["exit_code"] != 0 or x["counts"].get("status") != "ok"][-1]
                why = ("timed out" if bad.get("timed_out") else
                       bad["counts"].get("reason") or f"exit {bad['exit_code']}")
                failed.append(f"threads {t}: {len(v['runs']) - v['runs_ok']} of "
                              f"{len(v['runs'])} runs FAILED ({why})")
        if failed:
            others = (others if others != "-" else "") + " " + "; ".join(failed)
        ref = one or next(iter(th.values()), None)
        c = ref["counts"] if ref else {}
        steps = c.get("load_steps", c.get("steps"))
        fact = c.get("factorizations", c.get("linear_solver_setups"))
        fails = (f"{c.get('convergence_failures', c.get('cutbacks', '-'))}/"
                 f"{c.get('error_test_failures', '-')}")
        counts = (f"{steps}, {c.get('newton_iterations')}, "
                  f"{c.get('jacobian_evaluations')}, {fact}, {fails}") if c else "-"
        acc = ref.get("accuracy") if ref else None
        acc_text = acc.get("summary", acc.get("error", "-")) if acc else "-"
        held = ("-" if not acc or acc.get("pass") is None
                else ("yes" if acc["pass"] else "NO"))
        title = r["title"] + (" (QUICK variant, see overrides)" if r.get("quick") else "")
        lines.append(f"| {title} | {r['mbdyn']} | {r['alula_issue']} | < {r['target_s']} s"
                     f" | {ours} | {ratio} | {others} | {counts} | {acc_text} | {held} |")
    m = results.get("machine", {})
    b = results.get("binary", {})
    lines.append("")
    lines.append(f"Machine: {m.get('cpu_model')}, {m.get('cores')} cores, "
                 f"{m.get('memory_GiB')} GiB, {m.get('kernel', '').split(' #')[0]}; "
                 f"binary {b.get('path')} ({b.get('version')}, commit "
                 f"{(b.get('git_commit') or '?')[:10]}"
                 f"{' with uncommitted changes' if b.get('git_dirty') else ''}, "
                 f"{b.get('compiler')}); median of {results.get('repeat')} runs. "
                 "Conv./err. failures: IDA's convergence and error-test failures "
                 "(statics: cut-backs/-).")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--alula", default=os.path.join(ROOT, "build", "bin", "alula"),
                    help="the alula binary (default: build/bin/alula of this checkout)")
    ap.add_argument("--root", default=ROOT,
                    help="the checkout whose configs/ and tests/data/ are used")
    ap.add_argument("--cases", default=None,
                    help="comma-separated subset of: "
                         + ",".join(c["key"] for c in cases_module.CASES))
    ap.add_argument("--repeat", type=int, default=5, help="runs per case (default 5)")
    ap.add_argument("--threads", default="1",
                    help="comma-separated thread counts, 'auto' for the kernel's own "
                         "choice (default 1)")
    ap.add_argument("--quick", action="store_true",
                    help="the cases' short variants (coarse meshes, a fraction of the "
                         "simulated time): a smoke run of the script, not a benchmark")
    ap.add_argument("--out", default=None,
                    help="results file (default bench/results/<date>.json, "
                         "<date>_quick.json with --quick)")
    ap.add_argument("--merge", action="store_true",
                    help="keep the other cases of an existing results file")
    ap.add_argument("--timeout", type=float, default=None,
                    help="seconds after which a run is killed (default none)")
    ap.add_argument("--keep", default=None,
                    help="directory for the runs' outputs, kept (default: a temporary "
                         "one, removed)")
    ap.add_argument("--table", action="store_true", help="print the markdown table")
    ap.add_argument("--from", dest="from_file", default=None,
                    help="print the table of an existing results file and exit")
    ap.add_argument("--list", action="store_true", help="list the cases and exit")
    a = ap.parse_args(argv)

    if a.list:
        for c in cases_module.CASES:
            print(f"{c['key']:16s} {c['title']}: {c['config']} "
                  f"{' '.join('--set ' + o for o in c['overrides'])} (target "
                  f"{c['target_s']} s)")
        return 0
    if a.from_file:
        with open(a.from_file) as f:
            print(table(json.load(f)))
        return 0

    keys = a.cases.split(",") if a.cases else [c["key"] for c in cases_module.CASES]
    unknown = [k for k in keys if k not in cases_module.BY_KEY]
    if unknown:
        ap.error(f"unknown case(s) {', '.join(unknown)}; --list shows them")
    threads = [t if t == "auto" else int(t) for t in a.threads.split(",")]
    alula = os.path.abspath(a.alula)
    if not os.access(alula, os.X_OK):
        ap.error(f"{alula} is not an executable (build it, or give --alula)")

    today = datetime.date.today().isoformat()
    out = a.out or os.path.join(ROOT, "bench", "results",
                                today + ("_quick" if a.quick else "") + ".json")
    results = {"format": "alula-bench-end-to-end 1", "cases": {}}
    if a.merge and os.path.exists(out):
        with open(out) as f:
            results = json.load(f)
    binary = binary_description(alula)
    results.update({
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "command": [sys.executable] + sys.argv,
        "repeat": a.repeat,
        "machine": machine_description(),
        "binary": binary,
    })

    keep = a.keep or tempfile.mkdtemp(prefix="alula_bench_")
    try:
        for key in keys:
            r = bench_case(cases_module.BY_KEY[key], alula, threads, a.repeat, a.quick,
                           a.timeout, keep, os.path.abspath(a.root))
            r["binary"] = {k: binary.get(k) for k in ("path", "version", "git_commit",
                                                      "git_dirty")}
            r["load_average_at_end"] = list(os.getloadavg())
            results["cases"][key] = r
            os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
            tmp = out + ".tmp"
            with open(tmp, "w") as f:  # after every case: a long series keeps its part
                json.dump(results, f, indent=1)
                f.write("\n")
            os.replace(tmp, out)
    finally:
        if not a.keep:
            shutil.rmtree(keep, ignore_errors=True)
    print(f"[bench] wrote {out}", file=sys.stderr)
    if a.table:
        print(table(results))
    failed = [k for k in keys for t in results["cases"][k]["threads"].values()
              if t["runs_ok"] < len(t["runs"])]
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
