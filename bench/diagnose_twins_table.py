#!/usr/bin/env python3
"""The blind suite's table (bench/diagnose-twins.sh): per withheld effect, how often the
diagnosis names it first and in its top two, false alarms on the null twins, the zone's IoU
along the path, the strength's error and the gap closed. Reads OUT/truth/*.truth.json and
OUT/diagnoses/<name>/diagnosis.json."""
import glob
import json
import os
import sys

out = sys.argv[1]
kinds = ["none", "calibration", "friction_zone", "velocity_weakening", "entrainment", "terrain_change"]
# The strength compared for each kind: truth's strength name -> the candidate's parameter.
strength_key = {"calibration": "wall_friction_change", "friction_zone": "friction_change",
                "velocity_weakening": "weak_friction", "entrainment": "entrained_volume_m3"}


def iou(a, b):
    lo, hi = max(a[0], b[0]), min(a[1], b[1])
    inter = max(0.0, hi - lo)
    union = (a[1] - a[0]) + (b[1] - b[0]) - inter
    return inter / union if union > 0 else float("nan")


rows = {k: [] for k in kinds}
for tf in sorted(glob.glob(os.path.join(out, "truth", "*.truth.json"))):
    name = os.path.basename(tf)[: -len(".truth.json")]
    df = os.path.join(out, "diagnoses", name, "diagnosis.json")
    if not os.path.exists(df):
        continue
    truth, diag = json.load(open(tf)), json.load(open(df))
    kind = truth["effect"]
    expected = truth.get("expected", kind)  # a terrain change: `unexplained`
    ranked = [c["effect"] for c in diag["candidates"] if c["effect"] != "none"]
    named = diag["effect"]
    top2 = named == expected or (expected not in ("none", "unexplained") and expected in ranked[:2])
    cand = next((c for c in diag["candidates"] if c["effect"] == kind), None)
    r = {"name": name, "named": named, "first": named == expected, "top2": top2,
         "iou": float("nan"), "strength_error": float("nan"), "closed": float("nan"),
         "sims": diag["simulations"], "wall": diag["wall_time_s"]}
    if cand and kind != "none":
        if "zone" in truth and cand.get("zone"):
            z = cand["zone"]
            r["iou"] = iou((truth["zone"]["chainage_min_m"], truth["zone"]["chainage_max_m"]),
                           (z["chainage_min_m"], z["chainage_max_m"]))
        true_value = truth["strength"]["value"]
        fitted = cand["parameters"].get(strength_key.get(kind, ""))
        if fitted is not None and true_value:
            r["strength_error"] = (fitted - true_value) / abs(true_value)
        if cand.get("closed_fraction") is not None:
            r["closed"] = cand["closed_fraction"]
    rows[kind].append(r)


def fmt(values, pattern):
    v = [x for x in values if x == x]
    return pattern.format(sum(v) / len(v)) if v else "—"


print("| withheld effect | twins | named first | in top two | named (each twin) | zone IoU | strength error | gap closed | simulations | wall s |")
print("|---|---|---|---|---|---|---|---|---|---|")
for k in kinds:
    rs = rows[k]
    if not rs:
        continue
    print("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
        k, len(rs), sum(r["first"] for r in rs), sum(r["top2"] for r in rs),
        ", ".join(r["named"] for r in rs), fmt([r["iou"] for r in rs], "{:.2f}"),
        fmt([abs(r["strength_error"]) for r in rs], "{:.0%}"), fmt([r["closed"] for r in rs], "{:.0%}"),
        fmt([r["sims"] for r in rs], "{:.0f}"), fmt([r["wall"] for r in rs], "{:.0f}")))
alarms = sum(1 for r in rows["none"] if r["named"] != "none")
total = sum(len(v) for v in rows.values())
first = sum(r["first"] for v in rows.values() for r in v)
print(f"\nnamed first in {first} of {total}; false alarms on null twins: {alarms} of {len(rows['none'])}")
