#!/usr/bin/env python3
"""Write the seed corpora of the cli, mission and world fuzz targets (tests/fuzz/corpus/)
from the shipped configs, reproducibly. (The dds_sample seeds come from
make_dds_sample_seeds, a C++ tool: they are Cyclone DDS's encoding.)

- cli/: typical command lines, one argument per line.
- mission/: every config/missions/*.yaml as is, and a few with `--set` overrides after a
  "#--set" line (the mission target's input format).
- world/: every config/worlds/*.yaml with its PGM shrunk (each block of k x k pixels becomes
  its darkest pixel, the resolution k times coarser, landmarks and patches outside the smaller
  image dropped) so that a seed stays a few KB; the YAML, a NUL byte, then the PGM (the world
  target's input format), the image renamed map.pgm. Plus plain (P2), 16-bit and negated
  variants of one world.

It also writes the libFuzzer dictionaries cli.dict (commands and flags, from
apps/src/cli.cpp: its kCommands table and the flags its define functions register) and mission.dict (every key a loader reads and every mode name, from the
sources), which run_fuzzers.sh passes with -dict.

Plain python3, no third-party modules:  python3 tests/fuzz/make_corpus.py
"""

import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CONFIG = os.path.join(ROOT, "config")
MAX_PIXELS = 4000  # per shrunk image

CLI = {
    "run_default": ["run"],
    "run_hallway_lockstep": ["run", "config/missions/hallway.yaml", "--clock", "lockstep", "--seed", "7",
                             "--out", "out/hallway", "--no-dds", "--quiet"],
    "run_sets": ["run", "config/missions/default.yaml", "--set", "sensor=stereo", "--set",
                 "planner.horizon=frontier_midpoint", "--set", "goal.position=[47,28.4,1.5]"],
    "run_inject": ["run", "--inject", "overrun:planning:every=5:ms=150", "--print-wiring=mermaid"],
    "run_faults": ["run", "--inject", "camera_blackout:at=8:for=1", "--inject", "imu_spike:gyro=2:accel=20:at=10",
                   "--inject", "sim_stall:at=3:ms=200", "--clock", "lockstep"],
    "campaign": ["campaign", "config/missions/hallway.yaml", "--runs", "20", "--vary", "sensor=lidar,stereo",
                 "--vary", "planner.rate_hz=5,20", "--set", "time_limit_s=30", "--jobs", "2", "--seed", "100",
                 "--out", "out/campaign"],
    "campaign_slurm": ["campaign", "config/missions/default.yaml", "--runs", "50", "--backend", "slurm",
                       "--slurm-partition", "batch", "--slurm-time", "0-01:30:00", "--slurm-arg", "--mem=2G",
                       "--jobs", "8", "--out", "out/slurm"],
    "campaign_resume": ["campaign", "--resume", "out/slurm", "--rerun-missing", "--slurm-time", "45"],
    "run_record_problems": ["run", "config/missions/hallway.yaml", "--record-problems", "out/problems.bin",
                            "--clock", "lockstep"],
    "monitor": ["monitor", "--domain", "3", "--interface", "lo", "--duration", "12.5", "--json", "--trace",
                "trace.csv"],
    "monitor_once": ["monitor", "--once"],
    "render": ["render", "config/worlds/hallway.yaml", "--pose", "8,9.6,1.5,0.3", "--out", "out/render", "--set",
               "camera.width=320"],
    "trim": ["trim", "config/airframes/edge540.yaml", "--speed", "6.5"],
    "summarize": ["summarize", "out/hallway"],
    "worlds": ["worlds", "generate", "--seed", "1000", "--count", "30", "--out", "out/worlds", "--airframe",
               "config/airframes/edge540.yaml", "--speed", "6"],
    "help": ["--help"],
    "summarize_help": ["summarize", "--help"],
}

MISSION_SETS = {
    "default_sets": ("default.yaml", ["sensor=lidar", "map=known", "estimator=truth", "planner.horizon=time",
                                      "tasks.planning.rate_hz=20"]),
    "hallway_sets": ("hallway.yaml", ["start.position=[8,9.6,1.4]", "goal.tolerance_m=1.0", "seed=9",
                                      "dds.enabled=false", "sensors.lidar.rate_hz=50"]),
    "hallway_world_set": ("hallway.yaml", ["world=config/worlds/hallway_feature_poor.yaml"]),
    "feature_poor_texture": ("hallway_feature_poor.yaml", ["world_texture.patch_fraction=0.2"]),
    "default_faults": ("default.yaml", ["faults=camera_blackout:at=8:for=1;frame_delay:at=9:for=1:ms=150"]),
    "hallway_fault_list": ("hallway.yaml", ["faults=[planner_infeasible:at=4:cycles=5, lidar_dropout:at=2:for=1, "
                                            "imu_bias_step:at=1:accel=0.3:gyro=0.03]"]),
}


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


def read_pgm(path):
    data = open(path, "rb").read()
    tokens, pos = [], 2
    while len(tokens) < 3:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        tokens.append(int(data[start:pos]))
    w, h, maxval = tokens
    assert data[:2] == b"P5" and maxval == 255
    pixels = data[pos + 1:pos + 1 + w * h]
    return w, h, [pixels[r * w:(r + 1) * w] for r in range(h)]


def shrink(w, h, rows, k):
    sw, sh = w // k, h // k
    out = []
    for r in range(sh):
        out.append(bytes(min(rows[r * k + i][c * k + j] for i in range(k) for j in range(k)) for c in range(sw)))
    return sw, sh, out


def pgm(sw, sh, rows, plain=False, maxval=255):
    if plain:
        lines = [" ".join(str(v * maxval // 255) for v in row) for row in rows]
        return f"P2\n{sw} {sh}\n{maxval}\n".encode() + "\n".join(lines).encode() + b"\n"
    if maxval > 255:
        body = b"".join(bytes(b for v in row for b in divmod(v * maxval // 255, 256)) for row in rows)
    else:
        body = b"".join(rows)
    return f"P5\n{sw} {sh}\n{maxval}\n".encode() + body


def shrunk_yaml(text, k, width_m, height_m, negate=False):
    out, res = [], None
    for line in text.splitlines():
        if line.startswith("#"):
            continue
        m = re.match(r"(\s*)- \[([^\]]*)\]", line)
        if m:
            x, y = (float(v) for v in m.group(2).split(",")[:2])
            if not (0 <= x <= width_m and 0 <= y <= height_m):
                continue
        if line.startswith("image:"):
            line = "image: map.pgm"
        elif line.startswith("resolution:"):
            res = float(line.split(":")[1])
            line = f"resolution: {res * k:g}"
        elif line.startswith("negate:") and negate:
            line = "negate: 1"
        out.append(line)
    return "\n".join(out) + "\n"


def world_seeds():
    seeds = {}
    for name in sorted(os.listdir(os.path.join(CONFIG, "worlds"))):
        if not name.endswith(".yaml"):
            continue
        text = open(os.path.join(CONFIG, "worlds", name)).read()
        image = re.search(r"^image:\s*(\S+)", text, re.M).group(1)
        res = float(re.search(r"^resolution:\s*(\S+)", text, re.M).group(1))
        w, h, rows = read_pgm(os.path.join(CONFIG, "worlds", image))
        k = 1
        while (w // k) * (h // k) > MAX_PIXELS:
            k += 1
        sw, sh, small = shrink(w, h, rows, k)
        yaml = shrunk_yaml(text, k, sw * k * res, sh * k * res)
        stem = name[:-5]
        seeds[stem] = yaml.encode() + b"\0" + pgm(sw, sh, small)
        if stem == "s_bend":
            seeds[stem + "_plain"] = yaml.encode() + b"\0" + pgm(sw, sh, small, plain=True)
            seeds[stem + "_16bit"] = yaml.encode() + b"\0" + pgm(sw, sh, small, maxval=65535)
            inverted = [bytes(255 - v for v in row) for row in small]
            seeds[stem + "_negate"] = (shrunk_yaml(text, k, sw * k * res, sh * k * res, negate=True).encode() + b"\0" +
                                       pgm(sw, sh, inverted))
    return seeds


SOURCE_DIRS = ["core", "model", "middleware", "sim", "estimation", "mapping", "planning", "control", "apps"]
KEY_CALL = re.compile(r'\b(?:get|getNumber|getInt|getEnum|getNumbers|getVec3|getPath|child|has|require)'
                      r'(?:<[^>(]*>)?\("([A-Za-z_0-9]+)"')
ENUM_NAME = re.compile(r'\{[A-Za-z_:]+, "([a-z_0-9]+)"\}')


def sources():
    for d in SOURCE_DIRS:
        for base, _, files in os.walk(os.path.join(ROOT, d)):
            for f in sorted(files):
                if f.endswith((".cpp", ".hpp")):
                    yield open(os.path.join(base, f), encoding="utf-8").read()


def write_dict(path, words):
    lines = ['"%s"' % w.replace("\\", "\\\\").replace('"', '\\"') for w in sorted(set(words))]
    write(path, ("\n".join(lines) + "\n").encode())


def dictionaries():
    keys = set()
    for text in sources():
        keys.update(KEY_CALL.findall(text))
        keys.update(ENUM_NAME.findall(text))
    write_dict(os.path.join(HERE, "mission.dict"), [k + ":" for k in keys] + list(keys) + ["#--set", "=", "."])
    cli = open(os.path.join(ROOT, "apps", "src", "cli.cpp"), encoding="utf-8").read()
    # Flags are string literals; commands are the first field of the rows of kCommands, and
    # the words their usage lines put after the command (`worlds generate`).
    table = cli[cli.index("kCommands[] = {"):]
    table = table[:table.index("};")]
    commands = re.findall(r'\{"([a-z]+)",', table)
    words = re.findall(r'"([a-z]+(?: [a-z]+)*) ', table)
    # ... and the words an argument is compared against (v == "measured", rest.front() != "generate").
    flags = re.findall(r'"(--?[a-z][a-z-=]*)"', cli) + re.findall(r'[!=]= "([a-z]+)"', cli) + commands
    flags += [w for line in words for w in line.split()]
    # --flag=value, as CLI11 takes it (--print-wiring's value comes only that way).
    flags += ["--print-wiring=", "--print-wiring=mermaid", "--print-wiring=text", "--out="]
    write_dict(os.path.join(HERE, "cli.dict"), flags + ["overrun:", "every=", "ms=", "realtime", "lockstep"])


def main():
    dictionaries()
    corpus = os.path.join(HERE, "corpus")
    for name, args in CLI.items():
        write(os.path.join(corpus, "cli", name + ".txt"), ("\n".join(args) + "\n").encode())
    missions = os.path.join(CONFIG, "missions")
    for name in sorted(os.listdir(missions)):
        if name.endswith(".yaml"):
            write(os.path.join(corpus, "mission", name), open(os.path.join(missions, name), "rb").read())
    for name, (base, sets) in MISSION_SETS.items():
        text = open(os.path.join(missions, base)).read()
        write(os.path.join(corpus, "mission", name + ".yaml"), (text + "#--set\n" + "\n".join(sets) + "\n").encode())
    for name, data in world_seeds().items():
        write(os.path.join(corpus, "world", name + ".bin"), data)


if __name__ == "__main__":
    main()
