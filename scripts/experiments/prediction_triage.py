#!/usr/bin/env python3
"""Did the planner's map hold the wall a flight ran into, and since when? (issue #19 part 3)

    python3 scripts/experiments/prediction_triage.py RUN_DIR [RUN_DIR ...]

Each RUN_DIR is an `aerobat run ... --out RUN_DIR --record-problems RUN_DIR/problems.jsonl`
of a flight that collided. The wall hit is the true world's rock within `--radius` (0.6 m) of
the collision point (the last row of trajectory.csv; the world is the one run.json names).
Every recorded problem holds the grid its cycle planned on: with map prediction
(planner.prediction_s > 0) the predicted map, without it the current map. For each run the
script prints when the wall hit was first in that grid (any of its cells occupied), how long
before the collision that was, and what the last cycles' grids held of it: so a failure where
the planner knew the wall for a second is told apart from one where no map had it in time,
which is the only failure a short prediction can help.
"""
import argparse
import csv
import json
import math
import os
import sys


def read_pgm(path):
    with open(path, 'rb') as f:
        data = f.read()
    fields = []
    i = 0
    while len(fields) < 4:
        while data[i:i + 1].isspace():
            i += 1
        if data[i:i + 1] == b'#':
            while data[i:i + 1] not in (b'\n', b''):
                i += 1
            continue
        j = i
        while not data[j:j + 1].isspace():
            j += 1
        fields.append(data[i:j])
        i = j
    if fields[0] != b'P5':
        raise ValueError(f'{path}: not a binary PGM')
    w, h, maxval = int(fields[1]), int(fields[2]), int(fields[3])
    pix = data[i + 1:i + 1 + w * h]
    return w, h, maxval, pix


def load_world(yaml_path):
    """Occupied test over world coordinates, from the map_server YAML and PGM."""
    meta = {}
    with open(yaml_path) as f:
        for line in f:
            line = line.split('#', 1)[0].strip()
            if ':' in line:
                k, v = line.split(':', 1)
                meta[k.strip()] = v.strip()
    res = float(meta['resolution'])
    origin = [float(x) for x in meta['origin'].strip('[]').split(',')[:2]]
    negate = int(meta.get('negate', '0'))
    occ_t = float(meta.get('occupied_thresh', '0.65'))
    w, h, maxval, pix = read_pgm(os.path.join(os.path.dirname(yaml_path), meta['image']))

    def occupied(x, y):
        c = math.floor((x - origin[0]) / res)
        r_img = h - 1 - math.floor((y - origin[1]) / res)  # image rows run top-down
        if c < 0 or r_img < 0 or c >= w or r_img >= h:
            return True
        v = pix[r_img * w + c]
        p = (v / maxval) if negate else (maxval - v) / maxval
        return p > occ_t

    return occupied, res


def decode(grid_line):
    cells = []
    num = ''
    for ch in grid_line['cells']:
        if ch.isdigit():
            num += ch
        else:
            cells.extend([ch] * int(num))
            num = ''
    return cells


def triage(run_dir, radius):
    run = json.load(open(os.path.join(run_dir, 'run.json')))
    summary = json.load(open(os.path.join(run_dir, 'summary.json')))
    occupied, world_res = load_world(run['world'])
    with open(os.path.join(run_dir, 'trajectory.csv')) as f:
        rows = list(csv.DictReader(f))
    last = rows[-1]
    t_c, xc, yc = float(last['t']), float(last['true_x']), float(last['true_y'])
    # The wall hit: true rock within the radius of the collision point.
    wall = []
    n = int(math.ceil(radius / world_res))
    for i in range(-n, n + 1):
        for j in range(-n, n + 1):
            x, y = xc + i * world_res, yc + j * world_res
            if (x - xc) ** 2 + (y - yc) ** 2 <= radius ** 2 and occupied(x, y):
                wall.append((x, y))
    grids = {}
    cycles = []
    with open(os.path.join(run_dir, 'problems.jsonl')) as f:
        for line in f:
            j = json.loads(line)
            if 'grid' in j and 'problem' not in j:
                grids[j['grid']] = j
            elif 'problem' in j:
                cycles.append(j)
    decoded = {}
    out = []
    for c in cycles:
        g = grids[c['field']['grid']]
        if g['grid'] not in decoded:
            decoded[g['grid']] = decode(g)
        cells = decoded[g['grid']]
        res, (ox, oy) = g['resolution'], g['origin'][:2]
        counts = {'o': 0, 'u': 0, 'f': 0}
        for x, y in wall:
            col, row = math.floor((x - ox) / res), math.floor((y - oy) / res)
            if 0 <= col < g['width'] and 0 <= row < g['height']:
                counts[cells[row * g['width'] + col]] += 1
            else:
                counts['u'] += 1
        out.append((c['t_plan_ns'] * 1e-9, c['result']['feasible'], counts))
    first_seen = next((t for t, _, k in out if k['o'] > 0), None)
    infeasible_2s = sum(1 for t, ok, _ in out if not ok and t >= t_c - 2.0)
    cycles_2s = sum(1 for t, _, _ in out if t >= t_c - 2.0)
    return {
        'run': run_dir, 'outcome': summary.get('outcome'), 't_collision': t_c, 'at': (xc, yc),
        'wall_cells': len(wall), 'first_in_map': first_seen,
        'lead_s': None if first_seen is None else t_c - first_seen,
        'infeasible_2s': infeasible_2s, 'cycles_2s': cycles_2s, 'cycles': out,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('runs', nargs='+')
    ap.add_argument('--radius', type=float, default=0.6, help='the wall hit: rock this close to the collision, m')
    ap.add_argument('--last', type=int, default=4, help='cycles shown before the collision (0: none)')
    args = ap.parse_args()
    for d in args.runs:
        if not os.path.exists(os.path.join(d, 'problems.jsonl')):
            print(f'{d}: no problems.jsonl (fly it with --record-problems {d}/problems.jsonl)', file=sys.stderr)
            continue
        r = triage(d, args.radius)
        lead = 'never' if r['lead_s'] is None else f"{r['lead_s']:.2f} s before"
        print(f"{d}: {r['outcome']} at t={r['t_collision']:.2f} s ({r['at'][0]:.2f}, {r['at'][1]:.2f}); "
              f"the wall hit ({r['wall_cells']} cells) in the planner's map since {lead}; "
              f"{r['infeasible_2s']} of the {r['cycles_2s']} cycles in the 2 s before it infeasible")
        for t, ok, k in (r['cycles'][-args.last:] if args.last > 0 else []):
            print(f"    t={t:.2f} feasible={int(ok)} wall cells occupied {k['o']} unknown {k['u']} free {k['f']}")


if __name__ == '__main__':
    main()
