#!/usr/bin/env python3
"""Write the shipped 2.5D worlds (config/worlds/*.pgm + *.yaml) reproducibly.

A world is a ROS map_server map (DESIGN.md §3): a binary PGM (P5, 254 = free, 0 = occupied,
negate 0) plus a YAML with image, resolution, origin, thresholds, wall_height and landmarks.
Every world is solid rock with corridors carved out of it as axis-aligned rectangles, so the
borders are closed and every corner is 90 degrees. Landmarks sit exactly on wall faces (the
boundary between a free and an occupied cell) at several heights.

Plain python3, no third-party modules, no randomness beyond a fixed-seed LCG: running it twice
gives byte-identical files.

    python3 scripts/make_worlds.py [OUTPUT_DIR]     (default: config/worlds next to this script)
"""

import os
import sys

RES = 0.1  # m per cell
WALL_HEIGHT = 3.0  # m
FREE, OCCUPIED = 254, 0
LANDMARK_SPACING = 1.5  # m along a wall between landmarks
LANDMARK_HEIGHTS = (0.7, 1.3, 1.9, 2.5)  # m, cycled along each wall
LANDMARK_END_MARGIN = 0.4  # m kept free of landmarks at both ends of a wall segment


class Lcg:
    """Deterministic uniform numbers independent of the Python version."""

    def __init__(self, seed):
        self.state = seed & 0xFFFFFFFFFFFFFFFF

    def uniform(self, lo, hi):
        self.state = (self.state * 6364136223846793005 + 1442695040888963407) & 0xFFFFFFFFFFFFFFFF
        return lo + (hi - lo) * ((self.state >> 11) / float(1 << 53))


def cells(metres):
    """Metres to a whole number of cells (all layout numbers are multiples of RES)."""
    n = round(metres / RES)
    if abs(n * RES - metres) > 1e-9:
        raise ValueError("%r m is not a multiple of the resolution" % metres)
    return n


class World:
    def __init__(self, name, size_x, size_y, corridors, description, start, goal, width):
        self.name = name
        self.nx, self.ny = cells(size_x), cells(size_y)
        self.description = description
        self.start, self.goal, self.width = start, goal, width
        # free[j][i], j = 0 is the bottom row (y = origin.y), as in the world frame
        self.free = [[False] * self.nx for _ in range(self.ny)]
        for (x0, y0, x1, y1) in corridors:
            i0, j0, i1, j1 = cells(x0), cells(y0), cells(x1), cells(y1)
            if not (0 < i0 < i1 < self.nx and 0 < j0 < j1 < self.ny):
                raise ValueError("%s: corridor %r leaves no closed border" % (name, (x0, y0, x1, y1)))
            for j in range(j0, j1):
                for i in range(i0, i1):
                    self.free[j][i] = True
        self.landmarks = []

    def is_free(self, i, j):
        return 0 <= i < self.nx and 0 <= j < self.ny and self.free[j][i]

    def wall_segments(self):
        """Maximal straight runs of wall faces seen from free space.

        Yields (axis, line, lo, hi, normal): a face on x = line (axis 'x') or y = line
        (axis 'y'), spanning [lo, hi] along the other coordinate (in cells), with the unit
        normal sign pointing into free space."""
        runs = {}
        for j in range(self.ny):
            for i in range(self.nx):
                if not self.free[j][i]:
                    continue
                if not self.is_free(i + 1, j):
                    runs.setdefault(("x", i + 1, -1), []).append(j)
                if not self.is_free(i - 1, j):
                    runs.setdefault(("x", i, +1), []).append(j)
                if not self.is_free(i, j + 1):
                    runs.setdefault(("y", j + 1, -1), []).append(i)
                if not self.is_free(i, j - 1):
                    runs.setdefault(("y", j, +1), []).append(i)
        for (axis, line, normal) in sorted(runs):
            ks = sorted(runs[(axis, line, normal)])
            start = prev = ks[0]
            for k in ks[1:] + [None]:
                if k is not None and k == prev + 1:
                    prev = k
                    continue
                yield axis, line, start, prev + 1, normal
                if k is not None:
                    start = prev = k

    def place_wall_landmarks(self, seed):
        rng = Lcg(seed)
        count = 0
        for axis, line, lo, hi, _normal in self.wall_segments():
            length = (hi - lo) * RES
            usable = length - 2 * LANDMARK_END_MARGIN
            if usable < 0.5:
                continue
            n = max(1, int(usable / LANDMARK_SPACING + 0.5))
            for k in range(n):
                along = lo * RES + LANDMARK_END_MARGIN + (k + 0.5) * usable / n
                along += rng.uniform(-0.25, 0.25) * usable / n
                z = LANDMARK_HEIGHTS[count % len(LANDMARK_HEIGHTS)] + rng.uniform(-0.15, 0.15)
                count += 1
                face = line * RES
                p = (face, along, z) if axis == "x" else (along, face, z)
                self.landmarks.append(tuple(round(c, 3) for c in p))

    def write(self, out_dir):
        self.write_pgm(out_dir)
        write_yaml(out_dir, self.name, self.name + ".pgm", self, self.description, self.landmarks, [])

    def write_pgm(self, out_dir):
        pgm = os.path.join(out_dir, self.name + ".pgm")
        with open(pgm, "wb") as f:
            f.write(b"P5\n# aerobat world %s, made by scripts/make_worlds.py\n%d %d\n255\n"
                    % (self.name.encode(), self.nx, self.ny))
            rows = bytearray()
            for j in reversed(range(self.ny)):  # image row 0 is the top (largest y)
                rows.extend(FREE if c else OCCUPIED for c in self.free[j])
            f.write(bytes(rows))


def write_yaml(out_dir, name, image, geometry, description, landmarks, extra_lines):
    lines = [
        "# Generated by scripts/make_worlds.py -- edit the script, not this file.",
        "# " + description,
        "# Size %.1f m x %.1f m, corridors %.1f m wide." % (geometry.nx * RES, geometry.ny * RES, geometry.width),
        "# Suggested start (x, y, z, yaw): %s; goal (x, y, z): %s." % (fmt(geometry.start), fmt(geometry.goal)),
        "image: %s" % image,
        "resolution: %s" % RES,
        "origin: [0.0, 0.0, 0.0]",
        "negate: 0",
        "occupied_thresh: 0.65",
        "free_thresh: 0.196",
        "wall_height: %s" % WALL_HEIGHT,
    ]
    lines += extra_lines
    lines.append("landmarks:")
    lines += ["  - [%s]" % fmt(p) for p in landmarks]
    with open(os.path.join(out_dir, name + ".yaml"), "w") as f:
        f.write("\n".join(lines) + "\n")


class Variant:
    """A world that shares another's PGM and landmarks but textures its surfaces differently
    (the world key wall_texture: feature-poor worlds, issue 17)."""

    def __init__(self, name, base, description, wall_texture):
        self.name, self.base, self.description = name, base, description
        self.wall_texture = wall_texture
        self.landmarks = base.landmarks
        self.nx, self.ny = base.nx, base.ny

    def write(self, out_dir):
        write_yaml(out_dir, self.name, self.base.name + ".pgm", self.base, self.description, self.landmarks,
                   self.wall_texture)


def fmt(values):
    return ", ".join("%g" % v for v in values)


def worlds():
    w = 3.2
    hallway = World(
        "hallway", 52.0, 38.0,
        [(2.0, 8.0, 40.0, 8.0 + w),       # A: main straight east; runs on past corner 1 as a dead end
         (30.0, 8.0, 30.0 + w, 30.0),     # B: north after the left corner
         (30.0, 30.0 - w, 50.0, 30.0),    # C: east after the right corner, to the goal
         (14.0, 1.0, 14.0 + w, 8.0),      # dead-end branch south off A
         (22.0, 17.0, 30.0, 17.0 + w),    # dead-end branch west off B
         (40.0, 30.0, 40.0 + w, 36.0)],   # dead-end branch north off C
        "Thesis hallway (ch. 5-6): corners and dead-end branches; start mid-straight, goal "
        "around two corners (left, then right).",
        (8.0, 9.6, 1.5, 0.0), (47.0, 28.4, 1.5), w)
    hallway.place_wall_landmarks(seed=1)

    straight = World(
        "straight_features", 42.0, 5.2, [(1.0, 1.0, 41.0, 1.0 + w)],
        "Thesis sec. 5.4 simplified case: straight hallway, goal straight ahead, one group of "
        "landmarks on the left wall.",
        (4.0, 2.6, 1.5, 0.0), (36.0, 2.6, 1.5), w)
    rng = Lcg(2)
    for x in (14.0, 14.8, 15.6, 16.4):
        for z in (0.9, 1.5, 2.1):
            straight.landmarks.append((round(x + rng.uniform(-0.2, 0.2), 3), 1.0 + w,
                                       round(z + rng.uniform(-0.15, 0.15), 3)))

    w = 3.0
    zigzag = World(
        "zigzag", 37.0, 32.0,
        [(2.0, 2.0, 20.0, 2.0 + w),          # east
         (20.0 - w, 2.0, 20.0, 17.0),        # left: north
         (20.0 - w, 17.0 - w, 35.0, 17.0),   # right: east
         (35.0 - w, 17.0 - w, 35.0, 30.0)],  # left: north to the goal
        "Zigzag: left, right, left; narrowest allowed corridors.",
        (5.0, 3.5, 1.5, 0.0), (33.5, 27.0, 1.5), w)
    zigzag.place_wall_landmarks(seed=3)

    w = 3.5
    u_turn = World(
        "u_turn", 32.0, 14.5,
        [(2.0, 9.0, 30.0, 9.0 + w),      # east
         (30.0 - w, 2.0, 30.0, 9.0 + w),  # right: south
         (4.0, 2.0, 30.0, 2.0 + w)],      # right: west to the goal
        "U-turn: two right turns back along a 3.5 m thick wall.",
        (6.0, 10.75, 1.5, 0.0), (8.0, 3.75, 1.5), w)
    u_turn.place_wall_landmarks(seed=4)

    w = 3.3
    s_bend = World(
        "s_bend", 38.0, 21.3,
        [(2.0, 16.0, 18.0, 16.0 + w),      # east
         (18.0 - w, 3.0, 18.0, 16.0 + w),  # right: south
         (18.0 - w, 3.0, 36.0, 3.0 + w)],  # left: east to the goal
        "S-bend: right, then left.",
        (5.0, 17.65, 1.5, 0.0), (33.0, 4.65, 1.5), w)
    s_bend.place_wall_landmarks(seed=5)
    w = 4.0
    circuit = World(
        "circuit", 60.0, 40.0,
        [(6.0, 2.0, 58.0, 2.0 + w),          # south side, east
         (58.0 - w, 2.0, 58.0, 38.0),        # east side, north
         (2.0, 38.0 - w, 58.0, 38.0),        # north side, west
         (2.0, 6.0, 2.0 + w, 38.0)],         # west side, south to a dead end short of the start
        "Circuit: four left corners round a 50 m x 30 m block, 4 m corridors; the goal lies 7 m "
        "from the start behind rock, so the way there is the whole lap (~165 m, 30+ s): the "
        "sustained real-time flight of the default mission.",
        (9.0, 4.0, 1.5, 0.0), (4.0, 9.0, 1.5), w)
    circuit.place_wall_landmarks(seed=6)

    hallway_poor = Variant(
        "hallway_feature_poor", hallway,
        "Thesis hallway, feature-poor (thesis sec. 5.3's open question): walls, floor and ceiling "
        "blank except random 0.5 m textured patches on 10 % of the area.",
        ["wall_texture: {patch_fraction: 0.1, patch_size_m: 0.5, seed: 1}"])
    # Sec. 5.4 with blank surfaces: one textured patch group on the left wall (y = 4.2) around
    # the landmark group, 0.8 m squares tiling x 13.6-16.8 m, z 0.5-2.5 m.
    patch_lines = ["wall_texture:", "  patches:   # [x, y, z, size]: the cube's intersection with the surfaces"]
    for x in (14.0, 14.8, 15.6, 16.4):
        for z in (0.9, 1.5, 2.1):
            patch_lines.append("    - [%s]" % fmt((x, 1.0 + 3.2, z, 0.8)))
    one_patch = Variant(
        "straight_one_patch", straight,
        "Thesis sec. 5.4 simplified case, feature-poor: the straight hallway blank except one "
        "textured patch group on the left wall, at the landmark group.",
        patch_lines)
    return [hallway, straight, zigzag, u_turn, s_bend, circuit, hallway_poor, one_patch]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "config", "worlds")
    os.makedirs(out_dir, exist_ok=True)
    for world in worlds():
        world.write(out_dir)
        print("%-20s %4d x %-4d cells  %5.1f x %4.1f m  %3d landmarks" % (
            world.name, world.nx, world.ny, world.nx * RES, world.ny * RES, len(world.landmarks)))


if __name__ == "__main__":
    main()
