"""The cases of issue 18's table: what each runs, the --quick variant, the figures the
issue compares with, and how its accuracy is measured.

The accuracy measures are ports of the validation tests' (the C++ under
tests/validation and tests/support), so a figure here is the one a test asserts on:

  sze31          tests/validation/test_shells.cpp (compare, at_lambda): the worst
                 deviation of (-u_tip, w_tip) from tests/data/sze2004/sze31_ref.dat at
                 its load levels, of the largest reference displacement (limit 1%).
  sze33/35/36    tests/validation/test_sze2004_paths.cpp: the features of the path the
                 tests assert (there is no published table of 3.3-3.6 in the
                 repository), and the final values beside those docs/validation/
                 README.md records for the same mesh, so a change of the path shows.
  case4_*        tests/support/flap_plate.hpp: the tip's z/L against
                 tests/data/chimakurthi2009/case4_5hz_tip.dat (RMS, largest) at the
                 reference's t f by linear interpolation; the energy balance
                 max |W - (dK + dU)| / max |W|; at 30 Hz the largest tip rotation.
  mav_drag       tests/validation/test_mav_wing.cpp: the energy imbalance
                 max |W_flap + W_drag + W_spring - K - U| / max |W_flap|.
  hover          tests/support/hover_cycles.hpp: the first cycle's mean thrust from
                 the air_impulse probe (exact to the steps), and the energy imbalance of
                 tests/validation/test_hover.cpp.
"""

import math
import os

# ---------------------------------------------------------------------------------
# Helpers shared by the measures (ports of tests/support/table_interpolation.hpp).


def interpolate(x, y, at):
    """y(at) by linear interpolation on increasing x; the end values outside."""
    # upper_bound: the first index with x[k] > at
    lo, hi = 0, len(x)
    while lo < hi:
        mid = (lo + hi) // 2
        if x[mid] > at:
            hi = mid
        else:
            lo = mid + 1
    k = lo
    if k == 0:
        return y[0]
    if k == len(x):
        return y[-1]
    w = (at - x[k - 1]) / (x[k] - x[k - 1])
    return (1.0 - w) * y[k - 1] + w * y[k]


def increasing(v):
    return all(v[i] > v[i - 1] for i in range(1, len(v)))


def read_table(path):
    """Whitespace-separated rows, '#' lines and blank lines skipped."""
    rows = []
    with open(path) as f:
        for line in f:
            if not line.strip() or line.startswith("#"):
                continue
            rows.append([float(v) for v in line.split()])
    return rows


# ---------------------------------------------------------------------------------
# Accuracy measures. Each takes (probes, summary, root, quick) and returns a dict:
# the figures, the test's limit where a test asserts one ("limit_*"), and "pass" when
# the figure is held against a limit.


def sze31_accuracy(p, summary, root, quick):
    # test_shells.cpp: at_lambda takes the first row with lambda >= l - 1e-12 and
    # interpolates from the row before it.
    ref = read_table(os.path.join(root, "tests/data/sze2004/sze31_ref.dat"))
    L = p["lambda"]

    def at_lambda(col, l):
        Y = p[col]
        for i in range(1, len(L)):
            if L[i] >= l - 1e-12:
                s = (l - L[i - 1]) / (L[i] - L[i - 1])
                return Y[i - 1] + s * (Y[i] - Y[i - 1])
        return Y[-1]

    largest = max(max(abs(r[1]), abs(r[2])) for r in ref)
    worst, at = 0.0, 0.0
    for r in ref:
        du = -at_lambda("tip_x", r[0]) - r[1]
        dw = at_lambda("tip_z", r[0]) - r[2]
        e = max(abs(du), abs(dw)) / largest
        if e > worst:
            worst, at = e, r[0]
    return {
        "summary": f"worst deviation {100 * worst:.3f}% of max (at P/Pmax {at:g})",
        "worst_deviation_of_max": worst,
        "worst_at_lambda": at,
        "limit_worst_deviation_of_max": 0.01,
        "final_minus_u_tip": -p["tip_x"][-1],
        "final_w_tip": p["tip_z"][-1],
        "pass": worst < 0.01 and abs(L[-1] - 1.0) < 1e-12,
    }


def _against_recorded(finals, recorded):
    """Relative differences of final values from the figures docs/validation/README.md
    records for the same mesh (rounded there to 4-5 digits: a difference below about
    1e-4 is the rounding)."""
    if recorded is None:
        return {}
    d = {f"{k}_vs_recorded": (finals[k] - v) / abs(v) for k, v in recorded.items()}
    d["largest_change_vs_recorded"] = max(abs(v) for v in d.values())
    return d


def _with_record(r):
    if "largest_change_vs_recorded" in r:
        r["summary"] += f"; finals within {r['largest_change_vs_recorded']:.1e} of the record"
    return r


def sze33_accuracy(p, summary, root, quick, recorded=None):
    A, B, L = p["A"], p["B"], p["lambda"]
    finals = {"W_A": A[-1], "W_B": B[-1]}
    checks = {
        "lambda_one": abs(L[-1] - 1.0) < 1e-12,
        "lambda_increasing": increasing(L),
        "A_increasing": increasing(A),
        "B_increasing": increasing(B),
        "B_above_A": B[-1] > A[-1],
        "A_above_100h": A[-1] > 100 * 0.03,
    }
    r = {"summary": f"W_A {A[-1]:.4f}, W_B {B[-1]:.4f} at P/Pmax = {L[-1]:g}", **finals,
         "checks": checks, "pass": all(checks.values())}
    r.update(_against_recorded(finals, recorded))
    return _with_record(r)


def sze35_accuracy(p, summary, root, quick, recorded=None):
    C, L = p["C"], p["lambda"]
    most_inwards = min(C)
    back_out = (C[-1] - most_inwards) / abs(most_inwards) if most_inwards else 0.0
    finals = {"w_A": p["wA"][-1], "minus_u_B": -p["B"][-1], "minus_u_C": -C[-1]}
    checks = {
        "lambda_one": abs(L[-1] - 1.0) < 1e-12,
        "sampled": len(C) > 10,
        "free_end_moves_back_out": back_out > 0.05,
        "wA_increasing": increasing(p["wA"]),
    }
    r = {"summary": f"w_A {finals['w_A']:.4f}, -u_B {finals['minus_u_B']:.4f}, "
                    f"-u_C {finals['minus_u_C']:.4f}; -u_C back out by {100 * back_out:.1f}%",
         **finals, "u_C_back_out_fraction": back_out, "limit_u_C_back_out_fraction": 0.05,
         "checks": checks, "pass": all(checks.values())}
    r.update(_against_recorded(finals, recorded))
    return _with_record(r)


def sze36_accuracy(p, summary, root, quick, recorded=None):
    L, A, B = p["lambda"], p["A"], p["B"]
    softest, at = 0.0, 0.0  # largest |dA/dlambda| over a step: the snap-through
    for i in range(1, len(L)):
        s = abs((A[i] - A[i - 1]) / (L[i] - L[i - 1]))
        if s > softest:
            softest, at = s, 0.5 * (L[i] + L[i - 1])
    finals = {"minus_W_A": -A[-1], "U_B": B[-1]}
    checks = {
        "lambda_one": abs(L[-1] - 1.0) < 1e-12,
        "sampled": len(L) > 10,
        "ovalises": min(B) < 0.0,
        "flattens": B[-1] > 0.0,
        "snap_in_0.13_0.22": 0.13 < at < 0.22,
    }
    r = {"summary": f"snap-through at P/Pmax {at:.3f}; -W_A {finals['minus_W_A']:.3f}, "
                    f"U_B {finals['U_B']:.3f}",
         **finals, "snap_lambda": at, "limit_snap_lambda": [0.13, 0.22],
         "checks": checks, "pass": all(checks.values())}
    r.update(_against_recorded(finals, recorded))
    return _with_record(r)


def energy_balance(W, K, U):
    """flap_plate.hpp energy_balance_error: max |W - (K - K0 + U - U0)| / max |W|."""
    worst = max(abs(W[i] - (K[i] - K[0] + U[i] - U[0])) for i in range(len(W)))
    scale = max(abs(w) for w in W)
    return worst / scale if scale > 0 else float("nan")


def case4_5hz_accuracy(rms_limit, largest_limit):
    def measure(p, summary, root, quick):
        ref = read_table(os.path.join(root, "tests/data/chimakurthi2009/case4_5hz_tip.dat"))
        tf, z = p["cycles"], p["tip_z_over_span"]
        # A full run covers the reference (two cycles of four); a --quick one only its
        # start: the reference points beyond the run are left out (the C++ would compare
        # them with the last value).
        end = tf[-1] + 1e-9
        d = [interpolate(tf, z, r[0]) - r[1] for r in ref if r[0] <= end]
        rms = math.sqrt(sum(x * x for x in d) / len(d)) if d else float("nan")
        largest = max((abs(x) for x in d), default=float("nan"))
        balance = energy_balance(p["clamp_work"], p["kinetic"], p["strain"])
        ok = (len(d) == 197 and abs(tf[-1] - 4.0) < 1e-9 and rms <= rms_limit
              and largest <= largest_limit and balance <= 0.15)
        return {
            "summary": f"tip z/L RMS {rms:.4f}, largest {largest:.4f} ({len(d)} points); "
                       f"energy balance {balance:.4f}",
            "tip_rms_over_span": rms,
            "tip_largest_over_span": largest,
            "reference_points": len(d),
            "energy_balance": balance,
            "limit_tip_rms_over_span": rms_limit,
            "limit_tip_largest_over_span": largest_limit,
            "limit_energy_balance": 0.15,
            "target_energy_balance": 0.02,
            "cycles_run": tf[-1],
            "pass": ok,
        }

    return measure


def case4_30hz_accuracy(p, summary, root, quick):
    tf = p["cycles"]
    rotation = max(p["tip_rotation_angle"])
    balance = energy_balance(p["clamp_work"], p["kinetic"], p["strain"])
    return {
        "summary": f"largest tip rotation {math.degrees(rotation):.1f} deg; "
                   f"energy balance {balance:.4f}",
        "largest_tip_rotation_deg": math.degrees(rotation),
        "limit_largest_tip_rotation_deg": 90.0,
        "energy_balance": balance,
        "cycles_run": tf[-1],
        "pass": abs(tf[-1] - 4.0) < 1e-9 and rotation > math.pi / 2,
    }


def mav_drag_accuracy(p, summary, root, quick):
    n = len(p["t"])
    largest = max(abs(w) for w in p["flap_work"])
    imbalance = max(abs(p["flap_work"][i] + p["drag_work"][i] + p["spring_work"][i]
                        - p["kinetic"][i] - p["strain"][i]) for i in range(n))
    frac = imbalance / largest if largest > 0 else float("nan")
    return {
        "summary": f"energy imbalance {frac:.4f} of the largest hinge work "
                   f"({largest:.4g} J)",
        "energy_imbalance": frac,
        "limit_energy_imbalance": 0.03,
        "largest_hinge_work_J": largest,
        "cycles_run": p["cycles"][-1] if "cycles" in p else None,
        "pass": frac < 0.03 and (quick or n == 201),
    }


def hover_accuracy(p, summary, root, quick, f=10.0):
    t = p["t"]

    def row_at(time):
        for i, ti in enumerate(t):
            if abs(ti - time) <= 1e-9 * (1.0 + abs(time)):
                return i
        return None

    I = p["air_impulse_y"]
    a, b = row_at(0.0), row_at(1.0 / f)
    if a is not None and b is not None:
        thrust = (I[b] - I[a]) * f
        what = "first-cycle mean thrust"
    else:  # a --quick run ends before the cycle does: the mean over the run
        thrust = (I[-1] - I[0]) / (t[-1] - t[0]) if t[-1] > t[0] else float("nan")
        what = f"mean thrust over t f in [0, {t[-1] * f:g}]"
    largest = max(abs(w) for w in p["flap_work"])
    imbalance = max(abs(p["flap_work"][i] + p["aero_work"][i] + p["spring_work"][i]
                        - p["kinetic"][i] - p["strain"][i]) for i in range(len(t)))
    frac = imbalance / largest if largest > 0 else float("nan")
    return {
        "summary": f"{what} {thrust:.4f} N; energy imbalance {frac:.4f}",
        "mean_thrust_N": thrust,
        "mean_thrust_over": what,
        "recorded_first_cycle_mean_thrust_N": 0.2836,
        "recorded_source": "docs/validation/hover.md (6 x 16, growing core, cycle 1)",
        "energy_imbalance": frac,
        "limit_energy_imbalance": 0.03,
        "pass": frac < 0.03,
    }


# ---------------------------------------------------------------------------------
# The table. target_s and the peers' figures are the issue's (issues show 18);
# "alula_issue_s" is the figure the issue gives for Alula when it was filed.


def _sze_mesh(name, n, probes, contributions=()):
    """--set overrides for a coarser mesh of a Sze config: the constants, and the node
    labels of the load and the probes that name mesh indices."""
    return [f"/constants/{k}={v}" for k, v in n.items()] + [
        f"{ptr}={label}" for ptr, label in list(contributions) + list(probes)]


CASES = [
    {
        "key": "sze31",
        "title": "Sze 3.1, 16x1",
        "config": "configs/sze2004/sze31_16x1.json",
        "overrides": [],
        "quick": [],  # already the quickest case
        "target_s": 0.1,
        "mbdyn": "0.4 s",
        "chrono": "0.11 s, Newton not converging",
        "alula_issue": "1.48 s (99 Jacobians)",
        "accuracy": sze31_accuracy,
    },
    {
        "key": "sze33",
        "title": "Sze 3.3, 10x80, full path",
        "config": "configs/sze2004/sze33_10x80.json",
        "overrides": [],
        "quick": _sze_mesh("sze33", {"nr": 3, "nc": 12},
                           [("/output/probes/0/node", "ring.0.12"),
                            ("/output/probes/1/node", "ring.3.12")],
                           [("/contributions/2/node", "ring.0.12"),
                            ("/contributions/3/node", "ring.3.12")]),
        "target_s": 13,
        "mbdyn": "131 s",
        "chrono": "needs 50 steps (80x10)",
        "alula_issue": "136 s",
        "accuracy": lambda p, s, r, q: sze33_accuracy(
            p, s, r, q, None if q else {"W_A": 13.776, "W_B": 17.414}),
    },
    {
        "key": "sze35",
        "title": "Sze 3.5, 16x24, full path",
        "config": "configs/sze2004/sze35_16x24.json",
        "overrides": [],
        "quick": _sze_mesh("sze35", {"na": 4, "nc": 6},
                           [("/output/probes/1/node", "cyl.0.6"),
                            ("/output/probes/2/node", "cyl.4.6")]),
        "target_s": 12,
        "mbdyn": "116-160 s",
        "chrono": "-",
        "alula_issue": "29.9 s",
        "accuracy": lambda p, s, r, q: sze35_accuracy(
            p, s, r, q,
            None if q else {"w_A": 2.757, "minus_u_B": 4.545, "minus_u_C": 3.278}),
    },
    {
        "key": "sze36",
        "title": "Sze 3.6, 40x40, full path",
        "config": "configs/sze2004/sze36_40x40.json",
        "overrides": [],
        "quick": _sze_mesh("sze36", {"n": 4},
                           [("/output/probes/0/node", "cyl.4.4"),
                            ("/output/probes/1/node", "cyl.4.0")],
                           [("/contributions/1/node", "cyl.4.4")]),
        "target_s": 20,
        "mbdyn": "fails at the snap-through (P/Pmax 0.165) after ~170 s",
        "chrono": "-",
        "alula_issue": "308 s (38 steps, 273 Jacobians)",
        "accuracy": lambda p, s, r, q: sze36_accuracy(
            p, s, r, q, None if q else {"minus_W_A": 83.67, "U_B": 34.79}),
    },
    {
        "key": "case4_5hz_16x6",
        "title": "Case 4, 5 Hz, 16x6, 4 cycles",
        "config": "configs/flap_plate/case4_5hz_16x6.json",
        "overrides": ["/output/vtu=false"],  # as the tests run it (flap_plate.hpp)
        "quick": ["/constants/cycles=0.05"],
        "target_s": 3,
        "mbdyn": "~490 s CPU (dt 1.5e-4)",
        "chrono": "-",
        "alula_issue": "133 s (3309 steps)",
        "accuracy": case4_5hz_accuracy(0.009, 0.022),  # test_flap_plate.cpp's limits
    },
    {
        "key": "case4_5hz_32x9",
        "title": "Case 4, 5 Hz, 32x9, 4 cycles",
        "config": "configs/flap_plate/case4_5hz.json",
        "overrides": ["/output/vtu=false"],
        "quick": ["/constants/cycles=0.02"],
        "target_s": 10,
        "mbdyn": "~1730 s CPU",
        "chrono": "~70 s (dt 1e-3), unconverged Newton",
        "alula_issue": "285 s",
        "accuracy": case4_5hz_accuracy(0.005, 0.012),  # the validation accuracy
    },
    {
        "key": "case4_30hz_32x9",
        "title": "Case 4, 30 Hz, 32x9, 4 cycles",
        "config": "configs/flap_plate/case4_30hz.json",
        "overrides": ["/output/vtu=false"],
        "quick": ["/constants/cycles=0.01"],
        "target_s": 120,
        "mbdyn": ">= 4870 s CPU",
        "chrono": "-",
        "alula_issue": "3405 s",
        "accuracy": case4_30hz_accuracy,
    },
    {
        "key": "mav_drag",
        "title": "MAV wing, one cycle under drag",
        "config": "configs/mav_wing/structure_drag.json",  # t_end = 1/f: one cycle
        "overrides": [],  # as test_mav_wing.cpp runs it (VTU every 1/40 cycle)
        "quick": ["/analysis/t_end=0.02/f"],
        "target_s": 3,
        "mbdyn": "-",
        "chrono": "-",
        "alula_issue": "42.5 s (2847 steps)",
        "accuracy": mav_drag_accuracy,
    },
    {
        "key": "hover",
        "title": "MAV wing in hover, one coupled cycle",
        "config": "configs/mav_wing/hover_uvlm.json",
        "overrides": ["/constants/cycles=1"],  # .ci/main's run (VTU every 1/8 cycle)
        # test_hover.cpp's coarse lattice, and a tenth of the down-stroke
        "quick": ["/aerodynamics/0/surfaces/0/nc=4", "/aerodynamics/0/surfaces/0/ns=8",
                  "/constants/steps=20", "/constants/wake_cycles=1",
                  "/analysis/t_end=0.05/f"],
        "target_s": 60,
        "mbdyn": "-",
        "chrono": "-",
        "alula_issue": "-",
        "accuracy": hover_accuracy,
    },
]

BY_KEY = {c["key"]: c for c in CASES}
