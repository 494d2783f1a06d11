#!/usr/bin/env python3
"""Tables and pictures of the perception experiments (scripts/experiments/perception.sh).

    python3 scripts/experiments/perception_tables.py OUTDIR [--svg-dir docs/img]

Reads every run's summary.json (and, for the s54 time series, trajectory.csv) under OUTDIR and
prints markdown: per arm success with a 95 % Wilson interval, means with 95 % bootstrap
intervals (2000 resamples, fixed seed), and paired per-seed differences against the arm
without the cost. Writes perception_s54.svg and perception_scarcity.svg into --svg-dir.
Only the Python standard library."""
import csv
import glob
import json
import math
import os
import random
import sys

METRICS = [
    ("final error (m)", lambda s: s["estimation"]["final_position_error_m"]),
    ("mean error (m)", lambda s: s["estimation"]["position_error_mean_m"]),
    ("mean tr P_pos (m²)", lambda s: s["estimation"]["position_cov_trace_mean_m2"]),
    ("final tr P_pos (m²)", lambda s: s["estimation"]["position_cov_trace_final_m2"]),
    ("visibility", lambda s: s["perception"]["visibility_mean"]),
    ("features tracked", lambda s: s["perception"]["features_tracked_mean"]),
    ("NEES pos/dof", lambda s: s["estimation"]["nees_position_per_dof"]),
]


def wilson(k, n, z=1.96):
    if n == 0:
        return (0.0, 0.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def boot(values, stat=lambda v: sum(v) / len(v), n=2000, seed=1):
    if not values:
        return (float("nan"),) * 3
    rng = random.Random(seed)
    m = stat(values)
    samples = sorted(stat([rng.choice(values) for _ in values]) for _ in range(n))
    return (m, samples[int(0.025 * n)], samples[int(0.975 * n) - 1])


def load_cell(folder):
    runs = {}
    for f in glob.glob(os.path.join(folder, "seed_*", "summary.json")):
        try:
            s = json.load(open(f))
        except (OSError, ValueError):
            continue
        runs[int(s["seed"])] = s
    return runs


def cells(campaign):
    out = {}
    for d in sorted(glob.glob(os.path.join(campaign, "*/"))):
        name = os.path.basename(d.rstrip("/"))
        out[name] = load_cell(d)
    return out


def fmt_ci(t, digits=3):
    m, lo, hi = t
    if math.isnan(m):
        return "–"
    return f"{m:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"


def arm_table(title, arms, baseline):
    """arms: list of (label, runs dict); baseline: label of the arm without the cost."""
    print(f"\n### {title}\n")
    head = "| arm | success [95 % CI] | " + " | ".join(m for m, _ in METRICS) + " |"
    print(head)
    print("|" + "---|" * (2 + len(METRICS)))
    for label, runs in arms:
        n = len(runs)
        k = sum(1 for s in runs.values() if s["success"])
        lo, hi = wilson(k, n)
        row = f"| {label} | {k}/{n} [{100*lo:.0f}–{100*hi:.0f} %] |"
        for _, get in METRICS:
            digits = 1 if "visib" in _ or "tracked" in _ else 3
            row += " " + fmt_ci(boot([get(s) for s in runs.values()]), digits) + " |"
        print(row)
    base = dict(arms)[baseline]
    print(f"\nPaired per seed against `{baseline}` (difference arm − baseline, mean [95 % bootstrap CI]; "
          "seeds where both runs exist):\n")
    print("| arm | seeds | " + " | ".join(m for m, _ in METRICS) + " | both reached | only baseline | only arm |")
    print("|" + "---|" * (5 + len(METRICS)))
    for label, runs in arms:
        if label == baseline:
            continue
        seeds = sorted(set(runs) & set(base))
        row = f"| {label} | {len(seeds)} |"
        for _, get in METRICS:
            digits = 1 if "visib" in _ or "tracked" in _ else 3
            d = [get(runs[s]) - get(base[s]) for s in seeds]
            row += " " + fmt_ci(boot(d), digits) + " |"
        both = sum(1 for s in seeds if runs[s]["success"] and base[s]["success"])
        ob = sum(1 for s in seeds if base[s]["success"] and not runs[s]["success"])
        oa = sum(1 for s in seeds if runs[s]["success"] and not base[s]["success"])
        print(row + f" {both} | {ob} | {oa} |")


def s54_series(campaign, svg_dir):
    """Mean visibility, position error and tr P_pos against time over the seeds (thesis Figs. 5.12-5.14)."""
    series = {}
    for name, label in (("planner.visibility_cost-0", "without"), ("planner.visibility_cost-1", "with")):
        acc = {}
        for f in glob.glob(os.path.join(campaign, name, "seed_*", "trajectory.csv")):
            for row in csv.DictReader(open(f)):
                if not row.get("visibility"):
                    continue
                t = round(float(row["t"]) * 10) / 10  # 0.1 s bins
                sd = [float(row[f"est_sd_pos_{a}"]) for a in "xyz"]
                v = (float(row["visibility"]), float(row["est_pos_err_m"]), sum(x * x for x in sd))
                a = acc.setdefault(t, [0.0, 0.0, 0.0, 0])
                for i in range(3):
                    a[i] += v[i]
                a[3] += 1
        series[label] = sorted((t, a[0] / a[3], a[1] / a[3], a[2] / a[3], a[3]) for t, a in acc.items())
    if not series.get("without"):
        return
    panels = [("visibility (sum of sigma per frame)", 1), ("position error (m)", 2), ("tr P_pos (m²)", 3)]
    W, H, pad = 760, 180, 50
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{len(panels) * (H + 40) + 40}" '
           'font-family="DejaVu Sans, Arial, sans-serif">',
           '<text x="10" y="20" font-size="14" font-weight="bold">Thesis §5.4 case: straight hallway, one feature '
           'patch, camera 100 Hz — mean over seeds 1–50</text>']
    colors = {"without": "#1f4e9c", "with": "#d62728"}
    t_max = max(p[0] for s in series.values() for p in s)
    for i, (title, col) in enumerate(panels):
        top = 40 + i * (H + 40)
        v_max = max(p[col] for s in series.values() for p in s) or 1.0
        out.append(f'<text x="{pad}" y="{top + 14}" font-size="12">{title}</text>')
        out.append(f'<rect x="{pad}" y="{top + 20}" width="{W - 2 * pad}" height="{H - 30}" fill="#f4f4f4"/>')
        for label, s in series.items():
            pts = " ".join(f"{pad + p[0] / t_max * (W - 2 * pad):.1f},{top + H - 10 - p[col] / v_max * (H - 30):.1f}"
                           for p in s if p[4] >= 5)
            out.append(f'<polyline fill="none" stroke="{colors[label]}" stroke-width="1.5" points="{pts}"/>')
        out.append(f'<text x="{pad + 4}" y="{top + 32}" font-size="9">{v_max:.3g}</text>')
        out.append(f'<text x="{W - pad - 30}" y="{top + H + 2}" font-size="9">{t_max:.1f} s</text>')
    y = len(panels) * (H + 40) + 30
    out.append(f'<text x="{pad}" y="{y}" font-size="11"><tspan fill="{colors["without"]}">— without the cost</tspan>'
               f'   <tspan fill="{colors["with"]}">— with the cost</tspan> (bins of 0.1 s with ≥ 5 runs)</text>')
    out.append("</svg>")
    os.makedirs(svg_dir, exist_ok=True)
    open(os.path.join(svg_dir, "perception_s54.svg"), "w").write("\n".join(out) + "\n")


def scarcity(out_dir, svg_dir):
    fractions = ["1", "0.3", "0.1", "0.03"]
    rows = []
    for world in ("hallway", "sbend"):
        for config in ("known", "lidar", "full"):
            camp = os.path.join(out_dir, f"scarcity_{world}_{config}")
            if not os.path.isdir(camp):
                continue
            for f in fractions:
                for cost in ("0", "1"):
                    runs = load_cell(os.path.join(camp, f"world_texture.patch_fraction-{f}__planner.visibility_cost-{cost}"))
                    if not runs:
                        continue
                    k = sum(1 for s in runs.values() if s["success"])
                    div = sum(s["estimation"]["divergences"] for s in runs.values())
                    fe = boot([s["estimation"]["final_position_error_m"] for s in runs.values()])
                    vis = sum(s["perception"]["visibility_mean"] for s in runs.values()) / len(runs)
                    trk = sum(s["perception"]["features_tracked_mean"] for s in runs.values()) / len(runs)
                    rows.append((world, config, f, cost, k, len(runs), div, fe, vis, trk))
    if not rows:
        return
    print("\n### Feature scarcity\n")
    print("| world | configuration | patch_fraction | cost | success [95 % CI] | divergences | final error (m) "
          "| visibility | features tracked |")
    print("|---|---|---|---|---|---|---|---|---|")
    for world, config, f, cost, k, n, div, fe, vis, trk in rows:
        lo, hi = wilson(k, n)
        print(f"| {world} | {config} | {f} | {'with' if cost == '1' else 'without'} | {k}/{n} "
              f"[{100*lo:.0f}–{100*hi:.0f} %] | {div} | {fmt_ci(fe)} | {vis:.1f} | {trk:.1f} |")
    # Picture: success and final error against patch_fraction, one line per (world, config, cost).
    W, H, pad = 760, 220, 60
    xs = {f: pad + i * (W - 2 * pad) / (len(fractions) - 1) for i, f in enumerate(fractions)}
    e_max = max(r[7][0] for r in rows if not math.isnan(r[7][0])) or 1.0
    colors = {("hallway", "known"): "#1f4e9c", ("hallway", "lidar"): "#2ca02c", ("hallway", "full"): "#d62728",
              ("sbend", "known"): "#6baed6", ("sbend", "lidar"): "#98df8a", ("sbend", "full"): "#ff9896"}
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W + 220}" height="{2 * H + 120}" '
           'font-family="DejaVu Sans, Arial, sans-serif">',
           '<text x="10" y="20" font-size="14" font-weight="bold">Feature scarcity: success and final position '
           'error against the textured fraction of the walls (20 seeds per point)</text>']
    for p, (title, get, vmax) in enumerate([("success rate", lambda r: r[4] / r[5], 1.0),
                                            ("final position error (m, mean)", lambda r: r[7][0], e_max)]):
        top = 40 + p * (H + 40)
        out.append(f'<text x="{pad}" y="{top + 12}" font-size="12">{title}</text>')
        out.append(f'<rect x="{pad}" y="{top + 20}" width="{W - 2 * pad}" height="{H - 30}" fill="#f4f4f4"/>')
        out.append(f'<text x="{pad - 40}" y="{top + 30}" font-size="9">{vmax:.2g}</text>')
        for f in fractions:
            out.append(f'<text x="{xs[f] - 8}" y="{top + H + 4}" font-size="9">{f}</text>')
        for key, color in colors.items():
            for cost, dash in (("0", ""), ("1", 'stroke-dasharray="5 3"')):
                pts = [(xs[r[2]], top + H - 10 - get(r) / vmax * (H - 30)) for r in rows
                       if (r[0], r[1]) == key and r[3] == cost and not math.isnan(get(r))]
                if pts:
                    out.append(f'<polyline fill="none" stroke="{color}" stroke-width="1.8" {dash} points="'
                               + " ".join(f"{x:.1f},{y:.1f}" for x, y in pts) + '"/>')
    y = 60
    for key, color in colors.items():
        out.append(f'<text x="{W + 10}" y="{y}" font-size="10" fill="{color}">{key[0]} {key[1]}</text>')
        y += 16
    out.append(f'<text x="{W + 10}" y="{y + 10}" font-size="10">solid: without the cost</text>')
    out.append(f'<text x="{W + 10}" y="{y + 26}" font-size="10">dashed: with the cost</text>')
    out.append(f'<text x="{pad}" y="{2 * H + 110}" font-size="10">patch_fraction (textured share of walls, floor, '
               'ceiling; 1 = fully textured)</text>')
    out.append("</svg>")
    os.makedirs(svg_dir, exist_ok=True)
    open(os.path.join(svg_dir, "perception_scarcity.svg"), "w").write("\n".join(out) + "\n")


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    out_dir = sys.argv[1]
    svg_dir = sys.argv[sys.argv.index("--svg-dir") + 1] if "--svg-dir" in sys.argv else "docs/img"
    c53 = cells(os.path.join(out_dir, "s53_cost"))
    p53 = cells(os.path.join(out_dir, "s53_plain"))
    if c53:
        arms = [("without", c53.get("planner.visibility_cost-0", {})), ("with (default)", c53.get("planner.visibility_cost-1", {}))]
        if p53:
            arms += [("plain eq. 5.2, capped at 5", p53.get("planner.visibility.max_iterations-5", {})),
                     ("plain eq. 5.2, 60 iterations", p53.get("planner.visibility.max_iterations-60", {}))]
        arm_table("§5.3: hallway, S-UKF-LG, known map, seeds 1–50", arms, "without")
    for name, title in (("s54", "§5.4: straight hallway, one feature patch, camera 100 Hz, seeds 1–50"),
                        ("default", "Default mission (circuit lap, stereo alone), seeds 1–30")):
        c = cells(os.path.join(out_dir, name))
        if c:
            arm_table(title, [("without", c.get("planner.visibility_cost-0", {})),
                              ("with", c.get("planner.visibility_cost-1", {}))], "without")
    s54_series(os.path.join(out_dir, "s54"), svg_dir)
    scarcity(out_dir, svg_dir)


if __name__ == "__main__":
    main()
