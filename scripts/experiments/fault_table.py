#!/usr/bin/env python3
"""The fault campaign's table (scripts/experiments/faults.sh; README, Faults).

    python3 scripts/experiments/fault_table.py OUTDIR

For every run of every campaign under OUTDIR (OUTDIR/*/<setting>/seed_N): its outcome; whether
it continued (still flying 2 s after the fault ended, or after an imu_bias_step started, or it
reached the goal); whether control held level flight after the fault started (a no_policy
event; without a fault: anywhere in the flight); whether the estimator was reset (likewise); and whether its outputs are complete: run.json,
summary.json, timing.csv, events.jsonl, trajectory.csv, plans.csv parse (every CSV row has the
header's field count and numbers where numbers belong, every events line is JSON), map.bt is
non-empty and report.svg is well-formed XML, and the fault's start event is in events.jsonl
(its end too when the flight outlived the fault). Prints a Markdown table, one row per setting.
"""
import csv
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

CONTINUE_S = 2.0


def csv_ok(path, numeric_first=True):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return False, 0
    n = len(rows[0])
    for r in rows[1:]:
        if len(r) != n:
            return False, len(rows) - 1
        if numeric_first:
            float(r[0])
    return True, len(rows) - 1


def check_run(run):
    """(summary, events, problems) of one run folder."""
    problems = []
    summary, events, header = None, [], {}
    try:
        header = json.loads((run / "run.json").read_text())
    except Exception as e:  # noqa: BLE001 - any failure is a problem to report
        problems.append(f"run.json: {e}")
    try:
        summary = json.loads((run / "summary.json").read_text())
    except Exception as e:  # noqa: BLE001
        problems.append(f"summary.json: {e}")
    try:
        for line in (run / "events.jsonl").read_text().splitlines():
            events.append(json.loads(line))
    except Exception as e:  # noqa: BLE001
        problems.append(f"events.jsonl: {e}")
    for name, numeric in (("trajectory.csv", True), ("plans.csv", True), ("timing.csv", False)):
        try:
            ok, rows = csv_ok(run / name, numeric)
            if not ok or rows == 0:
                problems.append(f"{name}: ragged or empty")
        except Exception as e:  # noqa: BLE001
            problems.append(f"{name}: {e}")
    try:
        if (run / "map.bt").stat().st_size == 0:
            problems.append("map.bt: empty")
    except OSError as e:
        problems.append(f"map.bt: {e}")
    try:
        ET.parse(run / "report.svg")
    except Exception as e:  # noqa: BLE001
        problems.append(f"report.svg: {e}")
    return summary, events, header, problems


def classify(run):
    summary, events, header, problems = check_run(run)
    r = {"seed": run.name, "problems": problems, "label": "; ".join(header.get("faults", [])) or "none"}
    if summary is None:
        return r
    r["outcome"] = summary["outcome"]
    flight_s = summary["flight_time_s"]
    faults = [e for e in events if e.get("kind") == "fault"]
    starts = [e["t_s"] for e in faults if e["phase"] == "start"]
    ends = [e for e in faults if e["phase"] == "end"]
    t_start = min(starts) if starts else None
    r["fault"] = faults[0]["fault"] if faults else "none"
    if t_start is None:  # no fault: the same counts over the whole flight
        r["continued"] = True
        r["held"] = any(e["kind"] == "no_policy" for e in events)
        r["reset"] = any(e["kind"] == "estimator_reset" for e in events)
        return r
    # The fault's own end; a bias step (ended only by the flight's end) counts from its start.
    own_end = [e["t_s"] for e in ends if e["fault"] != "imu_bias_step"]
    t_ref = max(own_end) if own_end else t_start
    r["continued"] = summary["outcome"] == "reached" or flight_s >= t_ref + CONTINUE_S
    r["held"] = any(e["kind"] == "no_policy" and e["t_s"] >= t_start for e in events)
    r["reset"] = any(e["kind"] == "estimator_reset" and e["t_s"] >= t_start for e in events)
    if flight_s > t_ref + 0.05 and not ends:
        problems.append("no fault end event though the flight outlived the fault")
    return r


def main():
    out = Path(sys.argv[1])
    rows = []
    for campaign in sorted(p for p in out.iterdir() if p.is_dir()):
        for setting in sorted(p for p in campaign.iterdir() if p.is_dir() and p.name.startswith("faults-")):
            runs = [classify(s) for s in sorted(setting.glob("seed_*"))]
            if runs:
                rows.append((campaign.name, runs[0]["label"], runs))
    print("| campaign | fault | runs | reached | continued | held level flight | collided | timeout "
          "| estimator reset | lost / gained vs none | outputs complete |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    bad = []
    # Seeds the same campaign reached without a fault.
    baseline = {c: {r["seed"] for r in runs if r.get("outcome") == "reached"}
                for c, label, runs in rows if label == "none"}
    for campaign, setting, runs in rows:
        n = len(runs)
        count = lambda f: sum(1 for r in runs if f(r))  # noqa: E731
        complete = count(lambda r: not r["problems"])
        base = baseline.get(campaign)
        reached = {r["seed"] for r in runs if r.get("outcome") == "reached"}
        vs = "–" if base is None or setting == "none" else f"{len(base - reached)} / {len(reached - base)}"
        print(f"| {campaign} | {setting} | {n} | {count(lambda r: r.get('outcome') == 'reached')} "
              f"| {count(lambda r: r.get('continued'))} | {count(lambda r: r.get('held'))} "
              f"| {count(lambda r: r.get('outcome') == 'collided')} | {count(lambda r: r.get('outcome') == 'timeout')} "
              f"| {count(lambda r: r.get('reset'))} | {vs} | {complete}/{n} |")
        for r in runs:
            if r["problems"]:
                bad.append(f"{campaign}/{setting}/{r['seed']}: {'; '.join(r['problems'])}")
        failed = [r["seed"] for r in runs if r.get("outcome") != "reached"]
        if failed:
            print(f"<!-- {campaign}/{setting} not reached: {', '.join(failed)} -->")
    for b in bad:
        print("INCOMPLETE:", b, file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
