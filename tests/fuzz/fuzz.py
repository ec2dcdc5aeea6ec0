#!/usr/bin/env python3
"""Scene fuzzer for the grainflow executable (docs/reliability.md, "Fuzzing").

Mangles the example scenes (values 0, -1, +-1e308, nan, inf, empty, garbage, unicode, long
strings; keys dropped, duplicated, misspelled; sections unclosed; files truncated), runs each
command under a timeout and classifies the outcome:

  error       exit 1-4, first stderr line `grainflow CMD: ...` naming a key, a file or a time
              (not deal.II's `<input string>` text, not a line ending in ':')
  success     exit 0 and every number in the outputs finite (declared `inf` cells allowed)
  crash       killed by a signal, another exit code, or a sanitizer report
  hang        still running at the timeout
  nonfinite   exit 0 with NaN/inf in a JSON or CSV output
  unclear     an error whose first line does not name a key, file or time, or is too long

Prints the counts and exits 1 if anything but `error` and `success` occurred.
Python 3 standard library only.

  tests/fuzz/fuzz.py --binary build/grainflow --seed 1 --count 30          # short (ctest)
  scripts/fuzz_long.sh build/grainflow                                      # >= 1000 scenes
"""

import argparse
import collections
import concurrent.futures
import json
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# Base scenes per command: the examples, made small enough to run in about a second
# (these keys are rewritten before mangling, so the mangles still reach them).
BASES = {
    "point": ["examples/point/%s.prm" % n for n in ("startup", "steady", "reversal", "cessation", "oscillatory", "rotation")],
    "dem": ["examples/dem/seed003_reversal.prm", "examples/dem/seed003_cessation.prm",
            "examples/dem/polydisperse_startup.prm", "examples/dem/lubricated_serial.prm"],
    "flow": ["examples/flow/planar_reversal.prm", "examples/flow/cylindrical_band.prm"],
    "calibrate": ["examples/calibration/dry_seed003/calibrate.prm"],
}
SHRINK = {
    "dem": {"Number": "108", "End time": "2", "Switch time": "1", "Checkpoint interval": "0.5",
            "Sample interval": "0.1", "Mixing time": "5", "Compression time": "5", "Relaxation time": "20"},
    "flow": {"End time": "2", "Switch time": "1", "Cells": "8", "Adaptive cycles": "1", "Time step": "0.02",
             "Profiles at": "0, 1, 2", "Interval": "0.25"},
    "point": {},
    # The sweep of TINY_DEM: three runs of 6 time units at rate 1, steady from strain 1 on.
    "calibrate": {"Jobs": "1", "Plots": "false", "Shear rates": "1", "Steady start strain": "1"},
}
TINY_DEM = """subsection Particles
  set Number = 108
  set Volume fraction = 0.6
end
subsection Contact
  set Law = parallel
  set Normal stiffness = 40000
  set Restitution = 0.8
  set Friction = 0.3
end
subsection Shear
  set Shear rate = 1
  set Switch time = 4
  set End time = 6
end
subsection Run
  set Sample interval = 0.02
  set Statistics = stress, pressure, ages
end
"""
FLAGS = {"point": [], "dem": ["--no-progress"], "flow": ["--quiet"], "calibrate": ["--quiet"]}

VALUES = ["0", "-1", "1e308", "-1e308", "nan", "inf", "-inf", "", "garbage#$%", "1.0.0", "φ≈ü∞",
          "0x1p3", "1e-308", "  ", "true", "-0"]
SET_RE = re.compile(r"^(\s*set\s+)([^=]+?)(\s*=\s*)(.*)$")


def shrink(text, command, workdir, base_dir):
    out = []
    for line in text.splitlines():
        m = SET_RE.match(line)
        if m:
            key = m.group(2).strip()
            if key in SHRINK[command]:
                line = m.group(1) + m.group(2) + m.group(3) + SHRINK[command][key]
            elif command == "calibrate" and key == "DEM scene":
                line = m.group(1) + m.group(2) + m.group(3) + os.path.join(workdir, "tiny_dem.prm")
            elif key == "History file":
                # Files a scene names are found beside the example, not beside the mangled copy.
                line = m.group(1) + m.group(2) + m.group(3) + os.path.join(base_dir, m.group(4).strip())
        out.append(line)
    return "\n".join(out) + "\n"


def mangle(text, rng):
    """One mangle of the scene text; returns (new text, description)."""
    lines = text.split("\n")
    sets = [i for i, l in enumerate(lines) if SET_RE.match(l)]
    ends = [i for i, l in enumerate(lines) if l.strip() == "end"]
    kind = rng.choice(["value"] * 6 + ["long", "drop", "duplicate", "misspell", "unclose", "truncate", "two"])
    if kind == "two":
        t, d1 = mangle(text, rng)
        t, d2 = mangle(t, rng)
        return t, d1 + " + " + d2
    if kind in ("value", "long", "drop", "duplicate", "misspell") and not sets:
        kind = "truncate"
    if kind == "unclose" and not ends:
        kind = "truncate"
    if kind in ("value", "long"):
        i = rng.choice(sets)
        m = SET_RE.match(lines[i])
        v = rng.choice(VALUES) if kind == "value" else rng.choice(["x", "9", "φ"]) * rng.choice([100, 100000])
        lines[i] = m.group(1) + m.group(2) + m.group(3) + v
        return "\n".join(lines), "%s = %r" % (m.group(2).strip(), v[:20] + ("..." if len(v) > 20 else ""))
    if kind == "drop":
        i = rng.choice(sets)
        d = lines.pop(i).strip()
        return "\n".join(lines), "dropped " + d
    if kind == "duplicate":
        i = rng.choice(sets)
        lines.insert(i + 1, lines[i])
        return "\n".join(lines), "duplicated " + lines[i].strip()
    if kind == "misspell":
        i = rng.choice(sets)
        m = SET_RE.match(lines[i])
        key = m.group(2)
        j = rng.randrange(len(key))
        bad = key[:j] + key[j + 1:] if rng.random() < 0.5 else key[:j] + "x" + key[j:]
        lines[i] = m.group(1) + bad + m.group(3) + m.group(4)
        return "\n".join(lines), "misspelled %r -> %r" % (key.strip(), bad.strip())
    if kind == "unclose":
        i = rng.choice(ends)
        lines.pop(i)
        return "\n".join(lines), "removed 'end' of line %d" % (i + 1)
    cut = rng.randrange(max(1, len(text)))
    return text[:cut], "truncated at byte %d of %d" % (cut, len(text))


def nonfinite_in_csv(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        header = f.readline().strip().split(",")
        for row, line in enumerate(f, 2):
            for col, cell in enumerate(line.strip().split(",")):
                c = cell.strip().lower()
                if c in ("nan", "-nan", "inf", "-inf", "+inf", "infinity"):
                    name = header[col] if col < len(header) else "?"
                    # Declared: the overflow bin of the age histograms has no upper edge.
                    if c == "inf" and name == "age_hi":
                        continue
                    return "%s: %s = %s on line %d" % (os.path.basename(path), name, cell, row)
    return None


def nonfinite_in_json(path):
    bad = []

    def constant(c):
        bad.append(c)
        return None

    try:
        with open(path, encoding="utf-8") as f:
            json.load(f, parse_constant=constant)
    except ValueError as e:
        return "%s: not JSON (%s)" % (os.path.basename(path), e)
    if bad:
        return "%s: %s" % (os.path.basename(path), bad[0])
    with open(path, encoding="utf-8") as f:
        if re.search(r'"-?(inf|nan)"', f.read()):
            return os.path.basename(path) + ": inf/nan as a string"
    return None


def check_outputs(outdir):
    for dirpath, _, files in os.walk(outdir):
        for name in files:
            p = os.path.join(dirpath, name)
            if name.endswith(".tmp"):
                return "temporary left: " + name
            problem = None
            if name.endswith(".csv"):
                problem = nonfinite_in_csv(p)
            elif name.endswith(".json"):
                problem = nonfinite_in_json(p)
            if problem:
                return problem
    return None


KEY_RE = re.compile(r"[A-Z][A-Za-z0-9_ ]*/[A-Za-z0-9_][A-Za-z0-9_ *()-]*")
FILE_RE = re.compile(r"\S+\.(prm|csv|json|bin|vtu|pvd|md|txt)\b|\S+:\d+:")
TIME_RE = re.compile(r"\bt = ")
PATH_RE = re.compile(r"(^|\s)/\S+")  # a file or folder named by its path


def classify(command, rc, stderr, outdir, timed_out):
    if timed_out:
        return "hang", ""
    if "AddressSanitizer" in stderr or "runtime error:" in stderr or "LeakSanitizer" in stderr:
        return "crash", stderr.strip().splitlines()[0] if stderr.strip() else "sanitizer"
    if rc < 0 or rc not in (0, 1, 2, 3, 4):
        return "crash", "exit %d" % rc
    if rc == 0:
        problem = check_outputs(outdir)
        return ("nonfinite", problem) if problem else ("success", "")
    lines = [l for l in stderr.splitlines() if l.strip()]
    if not lines:
        return "unclear", "(no message)"
    first = lines[0]
    prefix = "grainflow %s: " % command
    if not first.startswith(prefix) or len(first) > 400:
        return "unclear", first[:200]
    body = first[len(prefix):]
    # deal.II's parser text (several lines naming <input string>) or a first line that only
    # announces details is not a one-line error.
    if "<input string>" in stderr or body.rstrip().endswith(":"):
        return "unclear", first[:200]
    if KEY_RE.search(body) or FILE_RE.search(body) or PATH_RE.search(body) or TIME_RE.search(body) or body.startswith("-s "):
        return "error", first[:200]
    return "unclear", first[:200]


def run_one(args, case):
    command, base, text, desc, index = case
    work = os.path.join(args.workdir, "case%05d" % index)
    os.makedirs(work, exist_ok=True)
    scene = os.path.join(work, "scene.prm")
    with open(scene, "w", encoding="utf-8", errors="surrogatepass") as f:
        f.write(text)
    if command == "calibrate":
        # The sweep's DEM scene is referenced relative to the scene file.
        with open(os.path.join(work, "dem.prm"), "w") as f:
            f.write(TINY_DEM)
    outdir = os.path.join(work, "out")
    cmd = [args.binary, command, scene, "-o", outdir, "-s", "Budget/Max time=%g" % (args.timeout / 3)] + FLAGS[command]
    t0 = time.time()
    timed_out = False
    # One thread per run: --jobs runs share the cores, and a tiny DEM on two threads of a busy
    # machine spends ~1 ms per step in synchronisation (its budget estimate says so and stops it).
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True, env=env)
    try:
        _, err = p.communicate(timeout=args.timeout)
    except subprocess.TimeoutExpired:
        timed_out = True
        os.killpg(p.pid, signal.SIGKILL)
        _, err = p.communicate()
    stderr = err.decode("utf-8", errors="replace")
    outcome, detail = classify(command, p.returncode, stderr, outdir, timed_out)
    if outcome in ("error", "success") and not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return command, os.path.basename(base), desc, outcome, detail, time.time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", required=True, help="the grainflow executable")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=30, help="number of mangled scenes")
    ap.add_argument("--commands", default="point,dem,flow,calibrate")
    ap.add_argument("--weights", default="point=6,dem=2,flow=2,calibrate=1", help="relative share of each command")
    ap.add_argument("--timeout", type=float, default=20.0, help="seconds per run; the Budget/Max time is a third of it")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--workdir", default=None, help="scratch folder (default: a temporary one, removed)")
    ap.add_argument("--keep", action="store_true", help="keep the folders of every case")
    ap.add_argument("--verbose", action="store_true", help="one line per case")
    args = ap.parse_args()
    args.binary = os.path.abspath(args.binary)

    rng = random.Random(args.seed)
    commands = args.commands.split(",")
    weights = dict(w.split("=") for w in args.weights.split(","))
    pool = [c for c in commands for _ in range(int(weights.get(c, 1)))]
    own_workdir = args.workdir is None
    args.workdir = os.path.abspath(args.workdir) if args.workdir else tempfile.mkdtemp(prefix="grainflow_fuzz_")
    os.makedirs(args.workdir, exist_ok=True)
    with open(os.path.join(args.workdir, "tiny_dem.prm"), "w") as f:
        f.write(TINY_DEM)
    cases = []
    for i in range(args.count):
        command = rng.choice(pool)
        base = rng.choice(BASES[command])
        with open(os.path.join(ROOT, base), encoding="utf-8") as f:
            text = shrink(f.read(), command, args.workdir, os.path.dirname(os.path.join(ROOT, base)))
        text, desc = mangle(text, rng)
        cases.append((command, base, text, desc, i))

    counts = collections.Counter()
    per_command = collections.defaultdict(collections.Counter)
    bad = []
    t0 = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as ex:
        for command, base, desc, outcome, detail, seconds in ex.map(lambda c: run_one(args, c), cases):
            counts[outcome] += 1
            per_command[command][outcome] += 1
            if args.verbose:
                print("%-9s %-9s %5.1fs %-24s %s | %s" % (outcome, command, seconds, base, desc, detail))
            if outcome not in ("error", "success"):
                bad.append("%s %s (%s): %s -> %s" % (command, base, desc, outcome, detail))
    order = ["error", "success", "crash", "hang", "nonfinite", "unclear"]
    print("grainflow fuzz: %d scenes, seed %d, %.0f s" % (args.count, args.seed, time.time() - t0))
    print("  " + ", ".join("%s %d" % (k, counts[k]) for k in order))
    for c in commands:
        print("  %-9s " % c + ", ".join("%s %d" % (k, per_command[c][k]) for k in order if per_command[c][k]))
    for b in bad:
        print("  " + b)
    if own_workdir and not args.keep:
        shutil.rmtree(args.workdir, ignore_errors=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
