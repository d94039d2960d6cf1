#!/usr/bin/env python3
"""Bad runs derived from the decks in inputs/: each must be refused quickly and cleanly.

Every case is one of the shipped decks with one thing wrong: an unknown or misspelled option, a
value of the wrong type or out of range, a contradictory geometry, a missing, empty, truncated or
malformed particle or packing file (or one of another study or sheet count), an -out_dir that
cannot be written, a restart from something that is not this run's checkpoint. Each runs at
np = 2 under a timeout and must
  - exit non-zero within the timeout (else: a hang, or a bad input accepted),
  - print a line "fedem: ..." (else: a crash without a message), which should name the thing
    that is wrong (the option or the file; counted apart as "vague"),
  - leave no file in its -out_dir (else: a partial output).
The table lists case, outcome, seconds and the message; the last line reads
  fuzz: N cases, H hangs, C crashes without a message, P partial files
and the exit status is non-zero unless H, C and P are all 0 and no bad input was accepted.

usage: fuzz_decks.py [--quick] [--fedem PATH] [--np K] [--timeout S] [--only SUBSTRING] [--list]
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INPUTS = os.path.join(ROOT, "inputs")


def deck_options(path):
    """The deck's options in order: [(name, value or None)]."""
    out = []
    for line in open(path):
        line = line.split("#", 1)[0].strip()
        if not line.startswith("-"):
            continue
        parts = line.split(None, 1)
        out.append((parts[0], parts[1].strip() if len(parts) > 1 else None))
    return out


def is_real(v):
    try:
        float(v)
        return True
    except (TypeError, ValueError):
        return False


class Case:
    def __init__(self, name, deck, args, names, setup=None, quick=False):
        self.name, self.deck, self.args, self.names = name, deck, args, names
        self.setup = setup  # callable(work) -> extra args, run before the case
        self.quick = quick


def misspell(name):
    """A near miss of an option name: its last letter dropped (-dem_friction -> -dem_frictio)."""
    return name[:-1] if len(name) > 6 else name + "x"


# Out-of-range values of options the decks set (applied to every deck that sets the option).
OUT_OF_RANGE = [
    ("-dem_friction", "-0.5"), ("-dem_damping", "1.0"), ("-dem_damping", "-0.1"),
    ("-dem_young", "-1"), ("-dem_density", "0"), ("-dem_kt_kn", "-1"),
    ("-dem_rolling_beta", "-1"), ("-dem_rolling_eta", "-1"), ("-dem_dt", "-1e-5"),
    ("-dem_dt", "1"), ("-dem_steps", "-5"), ("-dem_wall_friction", "-1"),
    ("-pack_mean_diameter", "-0.01"), ("-pack_sd_diameter", "-1e-3"), ("-pack_porosity", "1.5"),
    ("-pack_layer_thickness", "0"), ("-pack_tolerance", "0"), ("-pack_shake_frequency", "0"),
    ("-pack_shake_time", "-1"), ("-pack_check_every", "0"), ("-pack_freeze_depth", "-1"),
    ("-pack_truncate_sd", "-1"), ("-pack_layer_tolerance", "-1e-9"),
    ("-fe_grid_layers", "-1"), ("-fe_grid_young", "-1"), ("-fe_grid_poisson", "0.6"),
    ("-fe_grid_density", "0"), ("-fe_grid_rib_width", "0"), ("-fe_grid_trans_ribs", "0"),
    ("-fe_interval", "0"), ("-iface_friction", "-1"), ("-iface_young", "0"),
    ("-footing_width", "-0.07"), ("-footing_increment", "0"), ("-footing_increment", "-5e3"),
    ("-footing_min_increment", "0"), ("-footing_failure_settlement", "0"),
    ("-footing_friction", "-1"), ("-footing_seat_pressure", "-1"),
    ("-shear_normal_stress", "-1"), ("-shear_rate", "0"), ("-shear_max_displacement", "0"),
    ("-shear_gap", "-1e-3"), ("-shear_tolerance", "0"), ("-shear_check_every", "0"),
    ("-shear_record_every", "0"), ("-shear_platen_friction", "-1"),
    ("-heap_steps", "-1"), ("-tension_strain", "-1"), ("-checkpoint_every", "-1"),
    ("-checkpoint_minutes", "-1"),
]

# Geometry that contradicts itself, by study.
GEOMETRY = {
    "footing": [("-footing_width", "5", "footing wider than the box"),
                ("-fe_grid_center", "5,5", "sheet outside the box"),
                ("-fe_grid_length", "3", "sheet longer than the box"),
                ("-pack_top_z", "-0.1", "sample top below the floor"),
                ("-footing_u", "1", "sheet below the floor"),
                ("-dem_box", "0,0,0,0.09,0,0.45", "empty box")],
    "pack": [("-pack_top_z", "-0.1", "sample top below the floor"),
             ("-pack_top_z", "5", "sample top above the box"),
             ("-pack_region", "5,6,0,1", "cloud region outside the box"),
             ("-dem_box", "0,0.46,0,0.06,0,0", "flat box")],
    "shear": [("-shear_gap", "1", "shear gap larger than the box"),
              ("-shear_max_displacement", "1", "travel beyond the box"),
              ("-pack_shear_box", "1,1,0.01,0.1", "shear box larger than the container"),
              ("-dem_box", "0,0.01,0,0.08,0,0.12", "container narrower than the shear box")],
    "dem": [("-dem_box", "0,-1,0,1,0,1", "inverted box")],
    "heap": [("-dem_box", "0,-1,0,1,0,1", "inverted box")],
    "geogrid_tension": [("-fe_grid_length", "-1", "negative sheet length")],
}

PARTICLE_FILES = {
    "empty": "",
    "nan": "1 0.1 0.1 0.1 nan\n2 0.2 0.1 0.1 0.005\n",
    "missing_columns": "1 0.1 0.1 0.1\n2 0.2 0.1\n",
    "negative_radius": "1 0.1 0.1 0.1 -0.005\n2 0.2 0.1 0.1 0.005\n",
    "duplicate_ids": "1 0.1 0.1 0.1 0.005\n1 0.2 0.1 0.1 0.005\n",
    "outside_box": "1 0.1 0.1 0.1 0.005\n2 50 0.1 0.1 0.005\n",
    "deep_overlap": "1 0.1 0.1 0.1 0.005\n2 0.1001 0.1 0.1 0.005\n",
    "not_numbers": "1 0.1 0.1 zero 0.005\n",
}


FULL_SCALE = {"footing", "pack-footing", "shear"}
# What a deck needs besides itself to run (the benchmark's bed comes from tools/bench.sh).
BASE_ARGS = {"bench": ["-dem_particles_file", os.path.join(INPUTS, "data", "demo_cloud.txt")]}


def write(path, text, mode="w"):
    with open(path, mode) as f:
        f.write(text)
    return path


def make_cases(decks):
    cases = []
    for deck in decks:
        base = os.path.splitext(os.path.basename(deck))[0]
        opts = deck_options(deck)
        study = dict(opts).get("-study", "dem")
        names = [n for n, _ in opts if n not in ("-study", "-out_dir")]
        reals = [n for n, v in opts if is_real(v) and n not in ("-study",)]
        cases.append(Case(f"{base}: unknown option", deck, ["-dem_frobnicate", "1"], ["-dem_frobnicate"],
                          quick=base == "shear-demo"))
        cases.append(Case(f"{base}: unknown group", deck, ["-frobnicate", "1"], ["-frobnicate"]))
        for n in names[:: max(1, len(names) // 4)][:4]:
            v = dict(opts)[n] or "1"
            cases.append(Case(f"{base}: misspelled {n}", deck, [misspell(n), v], [misspell(n)],
                              quick=base == "footing-demo" and n == names[0]))
        # The full-scale decks share their demos' options and code: names and geometry only.
        if base in FULL_SCALE:
            for n, v, what in GEOMETRY.get(study, []):
                cases.append(Case(f"{base}: {what} ({n} {v})", deck, [n, v], [n]))
            cases += out_dir_cases(deck, base)
            continue
        for n in reals[:: max(1, len(reals) // 3)][:3]:
            cases.append(Case(f"{base}: {n} not a number", deck, [n, "abc"], [n]))
        for n, v in OUT_OF_RANGE:
            if n in dict(opts):
                cases.append(Case(f"{base}: {n} {v}", deck, [n, v], [n],
                                  quick=(base, n) in (("footing-demo", "-dem_damping"), ("pack-demo", "-pack_porosity"))))
        for n, v, what in GEOMETRY.get(study, []):
            cases.append(Case(f"{base}: {what} ({n} {v})", deck, [n, v], [n],
                              quick=(base, n) == ("shear-demo", "-shear_gap")))
        if "-pack_file" in dict(opts) and base in ("footing-demo", "shear-demo"):
            cases += pack_file_cases(deck, base)
        if "-dem_particles_file" in dict(opts):
            cases += particle_file_cases(deck, base)
        cases += out_dir_cases(deck, base)
        cases += restart_cases(deck, base)
    return cases


def pack_file_cases(deck, base):
    data = os.path.join(INPUTS, "data")
    other = os.path.join(data, "shear-demo.h5" if base == "footing-demo" else "footing-demo-N0.h5")
    shipped = os.path.join(data, "footing-demo-N1.h5" if base == "footing-demo" else "shear-demo.h5")
    def truncated(work):
        p = os.path.join(work, "truncated.h5")
        blob = open(shipped, "rb").read()
        write(p, blob[: len(blob) // 2], "wb")
        return ["-pack_file", p]
    out = [Case(f"{base}: packing file missing", deck, ["-pack_file", "/nonexistent/packing.h5"],
                ["/nonexistent/packing.h5"], quick=base == "footing-demo"),
           Case(f"{base}: packing file empty", deck, [], ["empty.h5"],
                setup=lambda w: ["-pack_file", write(os.path.join(w, "empty.h5"), "")]),
           Case(f"{base}: packing file is text", deck, [], ["text.h5"],
                setup=lambda w: ["-pack_file", write(os.path.join(w, "text.h5"), "not an HDF5 file\n")]),
           Case(f"{base}: packing file truncated", deck, [], ["truncated.h5"], setup=truncated),
           Case(f"{base}: packing file a directory", deck, [], ["adir"],
                setup=lambda w: (os.makedirs(os.path.join(w, "adir")), ["-pack_file", os.path.join(w, "adir")])[1]),
           Case(f"{base}: packing of another study", deck, ["-pack_file", other], [os.path.basename(other)])]
    if base == "footing-demo":
        out.append(Case(f"{base}: packing of another sheet count", deck,
                        ["-pack_file", os.path.join(data, "footing-demo-N1.h5"), "-fe_grid_layers", "2"],
                        ["footing-demo-N1.h5"]))
    return out


def particle_file_cases(deck, base):
    out = [Case(f"{base}: particle file missing", deck, ["-dem_particles_file", "/nonexistent/cloud.txt"],
                ["/nonexistent/cloud.txt"], quick=base == "demo")]
    for what, text in PARTICLE_FILES.items():
        fname = f"{what}.txt"
        out.append(Case(f"{base}: particle file {what.replace('_', ' ')}", deck, [], [fname],
                        setup=lambda w, fname=fname, text=text:
                        ["-dem_particles_file", write(os.path.join(w, fname), text)],
                        quick=base == "demo" and what == "nan"))
    return out


def out_dir_cases(deck, base):
    return [Case(f"{base}: -out_dir is a file", deck, [], ["afile"],
                 setup=lambda w: ["-out_dir", write(os.path.join(w, "afile"), "x")],
                 quick=base == "pack-demo"),
            Case(f"{base}: -out_dir under a file", deck, [], ["afile2"],
                 setup=lambda w: ["-out_dir", os.path.join(write(os.path.join(w, "afile2"), "x"), "sub")])]


def restart_cases(deck, base):
    data = os.path.join(INPUTS, "data")
    return [Case(f"{base}: restart from a missing file", deck, ["-restart", "/nonexistent/ckpt.h5"],
                 ["/nonexistent/ckpt.h5"]),
            Case(f"{base}: restart from a directory without checkpoints", deck, [], ["emptydir"],
                 setup=lambda w: (os.makedirs(os.path.join(w, "emptydir")),
                                  ["-restart", os.path.join(w, "emptydir")])[1]),
            Case(f"{base}: restart from a text file", deck, [], ["bad_ckpt.h5"],
                 setup=lambda w: ["-restart", write(os.path.join(w, "bad_ckpt.h5"), "garbage\n")]),
            # A packing is a checkpoint-format file of the pack study: not a checkpoint of this run.
            Case(f"{base}: restart from another study's file", deck,
                 ["-restart", os.path.join(data, "shear-footing-sand.h5")], ["shear-footing-sand.h5"],
                 quick=base == "footing-demo")]


def run_case(case, fedem, np_, timeout, work):
    if os.path.exists(work):
        shutil.rmtree(work)
    os.makedirs(work)
    out_dir = os.path.join(work, "out")
    args = BASE_ARGS.get(os.path.splitext(os.path.basename(case.deck))[0], []) + list(case.args)
    if case.setup:
        args += case.setup(work)
    if "-out_dir" not in args:
        args += ["-out_dir", out_dir]
    else:
        out_dir = args[args.index("-out_dir") + 1]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    cmd = ["mpirun", "-np", str(np_), fedem, case.deck] + args
    t0 = time.time()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                         cwd=work, env=env, start_new_session=True)
    try:
        text, _ = p.communicate(timeout=timeout)
        rc = p.returncode
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        text, _ = p.communicate()
        rc = None
    seconds = time.time() - t0
    text = text.decode(errors="replace")
    lines = [l for l in text.splitlines() if re.match(r"^(\[rank \d+\] )?fedem: ", l)]
    message = lines[0] if lines else ""
    partial = []
    if os.path.isdir(out_dir):
        for d, _, files in os.walk(out_dir):
            partial += [os.path.join(d, f) for f in files]
    progress = re.search(r"^\[[a-z_]+\] step \d+", text, re.M) is not None
    if rc is None:
        outcome = "accepted (still running)" if progress else "HANG"
    elif rc == 0:
        outcome = "accepted"
    elif not message:
        outcome = "CRASH (no message)"
    elif partial:
        outcome = "PARTIAL"
    else:
        named = any(n in message for n in case.names)
        outcome = "ok" if named else "ok (vague)"
    last = text.strip().splitlines()[-1:] or [""]
    return outcome, seconds, message or last[0], partial


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="the ctest subset")
    ap.add_argument("--fedem", default=None, help="the fedem binary (default build/src/fedem, else fedem on PATH)")
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds a case may take (default 30)")
    ap.add_argument("--only", default="", help="run the cases whose name contains this")
    ap.add_argument("--list", action="store_true", help="list the cases; run nothing")
    a = ap.parse_args()
    fedem = a.fedem or (os.path.join(ROOT, "build", "src", "fedem")
                        if os.path.exists(os.path.join(ROOT, "build", "src", "fedem")) else shutil.which("fedem"))
    if not fedem or not os.path.exists(fedem):
        sys.exit("fuzz_decks: no fedem binary (build it, or give --fedem)")
    decks = sorted(os.path.join(INPUTS, f) for f in os.listdir(INPUTS) if f.endswith(".opts"))
    cases = [c for c in make_cases(decks) if (c.quick or not a.quick) and a.only in c.name]
    if a.list:
        for c in cases:
            print(c.name)
        print(f"{len(cases)} cases")
        return 0
    counts = {"HANG": 0, "CRASH (no message)": 0, "PARTIAL": 0, "accepted": 0, "vague": 0}
    root = tempfile.mkdtemp(prefix="fedem-fuzz-")
    print(f"{'case':<72} {'outcome':<24} {'s':>5}  message")
    for k, c in enumerate(cases):
        outcome, seconds, message, partial = run_case(c, fedem, a.np, a.timeout, os.path.join(root, str(k)))
        for key in counts:
            if outcome.startswith(key) or (key == "vague" and "vague" in outcome):
                counts[key] += 1
        shown = message[:150] + (f" [partial: {partial[0]}]" if partial else "")
        print(f"{c.name[:72]:<72} {outcome:<24} {seconds:5.1f}  {shown}", flush=True)
    shutil.rmtree(root, ignore_errors=True)
    print(f"fuzz: {counts['accepted']} bad input(s) accepted, {counts['vague']} message(s) not naming the option or file")
    h, c, p = counts["HANG"], counts["CRASH (no message)"], counts["PARTIAL"]
    print(f"fuzz: {len(cases)} cases, {h} hangs, {c} crashes without a message, {p} partial files")
    return 0 if h == c == p == counts["accepted"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
