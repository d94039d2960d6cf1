#!/usr/bin/env python3
"""Checks the logic of the direct-shear tools (tools/shear_sweep.py, tools/plot_shear.py,
tools/calibrate_friction.py) without fedem: synthetic run folders (summary.json and shear.csv
written by a fake runner from known functions) in a temporary folder.

  - the Mohr-Coulomb fits recover c and phi of exact points to 1e-6 (least squares and through
    the origin), and fit no c to a single normal stress;
  - the sweep runs every case once through an injected runner (the command carries the case's
    friction, normal stress and folder), collects sweep.csv and envelopes.csv (c and phi of the
    synthetic envelope to 1e-6), draws its three PNG files, reuses finished runs (a second sweep runs
    nothing; one summary.json removed, that case alone runs again), with --seeds 2 runs each case
    on two packings (their own -pack_seed and -pack_file) and reports mean and SD; --dry-run
    runs and writes nothing; a reused folder of another friction is refused; bad lists, a missing
    deck, options the tool sets and a fedem without the shear study are one-line errors, non-zero;
  - the calibration (safeguarded regula falsi) converges on a synthetic phi(mu) to the tolerance
    within the run budget, also with a tight tolerance; its CLI writes calibration.json and the
    final line; a second call reuses every run; it starts from a sweep's runs in the same folder;
    with several packings the uncertainty is the bracket's half-width plus SD / slope; a target
    outside [phi(lo), phi(hi)] is refused naming the end to move.

Usage: /usr/bin/python3 tests/shear/check_shear_tools.py   (exit 0: pass; non-zero: fail)
Needs numpy-free Python 3 for the logic and matplotlib for the figures (/usr/bin/python3).
"""
import contextlib
import io
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(os.path.dirname(os.path.dirname(HERE)), "tools")
sys.path.insert(0, TOOLS)
import calibrate_friction as cf  # noqa: E402
import plot_shear  # noqa: E402
import shear_sweep as sw  # noqa: E402

FAILURES = []


def check(cond, what):
    if cond:
        print(f"ok    {what}")
    else:
        print(f"FAIL  {what}")
        FAILURES.append(what)


def close(a, b, tol):
    return isinstance(a, (int, float)) and math.isfinite(a) and abs(a - b) <= tol


# ---- synthetic runs ------------------------------------------------------------------------------

W_KPA = 0.3  # the weight of the grains above the shear plane, over the area


def env_c(mu):  # the synthetic peak envelope: c (kPa) and phi (deg) per friction
    return 2.0 * mu


def env_phi(mu):
    return 20.0 + 25.0 * mu / (1.0 + mu)


SEED_DC = {0: 0.0, 1: -0.4, 2: 0.4}  # a packing's offset of c (kPa): the scatter


def sweep_angles(mu, sigma_kpa, seed):
    """(phi_peak, phi_residual) of a synthetic run: tau_peak = c + sigma_n tan(phi) exactly."""
    sn = sigma_kpa + W_KPA
    tp = env_c(mu) + SEED_DC[seed] + sn * math.tan(math.radians(env_phi(mu)))
    tr = sn * math.tan(math.radians(env_phi(mu) - 3.0))
    return math.degrees(math.atan(tp / sn)), math.degrees(math.atan(tr / sn))


def calib_phi(mu):
    return 20.0 + 30.0 * (1.0 - math.exp(-1.8 * mu))


def calib_mu(phi):
    return -math.log(1.0 - (phi - 20.0) / 30.0) / 1.8


CALIB_DPHI = {0: 0.0, 1: -0.3, 2: 0.0, 3: 0.3}


def calib_angles(mu, sigma_kpa, seed):
    p = calib_phi(mu) + CALIB_DPHI[seed]
    return p, p - 4.0


def option(cmd, name):
    return cmd[cmd.index(name) + 1]


class FakeRunner:
    """Does what a fedem run would: writes summary.json and shear.csv into -out_dir, from angles(mu,
    sigma_kPa, seed). Records the commands."""

    def __init__(self, angles, fail_friction=None):
        self.angles, self.fail_friction, self.commands = angles, fail_friction, []

    def __call__(self, cmd, run_dir, log_path):
        self.commands.append(cmd)
        mu = float(option(cmd, "-dem_friction"))
        sigma = float(option(cmd, "-shear_normal_stress"))
        out = option(cmd, "-out_dir")
        seed = int(option(cmd, "-pack_seed")) if "-pack_seed" in cmd else 0
        with open(log_path, "w") as f:
            f.write("fake fedem\n")
        if self.fail_friction is not None and abs(mu - self.fail_friction) < 1e-12:
            with open(log_path, "a") as f:
                f.write("fedem: the sample did not consolidate\n")
            return 1
        pp, pr = self.angles(mu, sigma / 1e3, seed)
        sn = sigma / 1e3 + W_KPA
        rows = []
        for k in range(11):
            x = 0.9 * k
            ratio = math.tan(math.radians(pp)) * min(1.0, x / 3.0)
            rows.append(f"{500 * k},{1e-3 * k!r},{x!r},{ratio * sn!r},{ratio * sn!r},{ratio * sn!r},"
                        f"{sigma / 1e3!r},{sn!r},{sn!r},{ratio!r},{0.01 * x!r},1e-3,5e-4")
        with open(os.path.join(out, "shear.csv"), "w") as f:
            f.write("# direct shear (fake)\n" + ",".join(plot_shear.SHEAR_COLUMNS) + "\n" + "\n".join(rows) + "\n")
        doc = {"ranks": 2, "wall_seconds": {"total": 12.5},
               "results": {"study": "shear", "peak_friction_angle_deg": pp, "residual_friction_angle_deg": pr,
                           "peak_tau_over_sigma": math.tan(math.radians(pp)), "peak_shear_displacement_mm": 3.6,
                           "dilation_angle_deg": 5.0 + mu, "normal_stress_Pa": sigma, "friction": mu,
                           "particles": 6800, "inertial_number_max": 5e-4}}
        with open(os.path.join(out, "summary.json"), "w") as f:
            json.dump(doc, f)
        return 0


def quiet(fn, *a, **k):
    """fn's result and what it printed (stdout and stderr)."""
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        try:
            r = fn(*a, **k)
        except SystemExit as e:
            r = e.code
    return r, buf.getvalue()


def make_fedem(tmp, name, with_shear):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write("#!/bin/sh\n" + ("echo '  -shear_rate <0.01>: Speed'\n" if with_shear else "echo '  -pack_seed <1>'\n"))
    os.chmod(path, 0o755)
    return path


# ---- the checks ----------------------------------------------------------------------------------

def check_fits():
    c, phi = 3.25, 37.2
    sig = [25.3, 50.3, 100.3, 200.3]
    tau = [c + s * math.tan(math.radians(phi)) for s in sig]
    e = sw.mohr_coulomb(sig, tau)
    check(close(e["c_kPa"], c, 1e-6) and close(e["phi_deg"], phi, 1e-6),
          f"least-squares envelope: c {e['c_kPa']:.9f} kPa, phi {e['phi_deg']:.9f} deg (want {c}, {phi})")
    check(close(e["rms_kPa"], 0.0, 1e-9) and close(e["phi_se_deg"], 0.0, 1e-6), "exact points: rms and SE 0")
    e0 = sw.mohr_coulomb(sig, [s * math.tan(math.radians(phi)) for s in sig])
    check(close(e0["phi_origin_deg"], phi, 1e-6) and close(e0["c_kPa"], 0.0, 1e-6),
          "cohesionless points: the origin fit's phi and c = 0 recovered")
    e1 = sw.mohr_coulomb([50.0, 50.0], [40.0, 41.0])
    check(math.isnan(e1["c_kPa"]) and close(e1["phi_origin_deg"], math.degrees(math.atan(40.5 / 50)), 1e-9),
          "one normal stress: no c fitted, the origin fit on the mean")
    noisy = sw.mohr_coulomb([25, 50, 100], [20.5, 39.0, 76.5])
    check(math.isfinite(noisy["phi_se_deg"]) and noisy["phi_se_deg"] > 0, "scattered points: a standard error")


def check_lists():
    for text, bad in (("0,0.2,0.4", False), ("0,abc", True), ("", True), ("0.2,,0.4", True),
                      ("0.2,0.2", True), ("-0.1,0.2", True)):
        try:
            sw.parse_list(text, "--friction", minimum=0)
            refused = False
        except sw.UsageError:
            refused = True
        check(refused == bad, f"parse_list('{text}') {'refused' if bad else 'accepted'}")
    check(sw.case_name(0.68, 50e3) == "mu0.68_s50kPa" and sw.case_name(1.0, 12.5e3, 2) == "mu1_s12.5kPa_seed2",
          "folder names mu0.68_s50kPa, mu1_s12.5kPa_seed2")
    check(sw.parse_case_name("mu0.68_s50kPa_seed3") == (0.68, 50e3, 3) and sw.parse_case_name("figs") is None,
          "folder names parsed back")


def check_sweep(tmp, deck):
    out = os.path.join(tmp, "sweep")
    fedem = make_fedem(tmp, "fake-fedem", True)
    args = ["--deck", deck, "--friction", "0.2,0.68", "--sigma", "25e3,50e3,100e3", "--out", out,
            "--fedem", fedem, "--", "-pack_file", "/somewhere/demo.h5"]
    run = FakeRunner(sweep_angles)
    rc, text = quiet(sw.main, args, runner=run)
    check(rc == 0, f"sweep exit status 0 (got {rc})")
    check(len(run.commands) == 6, f"6 runs made (got {len(run.commands)})")
    cmd = run.commands[0]
    check(cmd[:4] == ["mpirun", "-np", "2", fedem] and cmd[4] == deck and option(cmd, "-dem_friction") == "0.2"
          and option(cmd, "-shear_normal_stress") == "25000"
          and option(cmd, "-out_dir") == os.path.join(os.path.abspath(out), "mu0.2_s25kPa")
          and cmd[-2:] == ["-pack_file", "/somewhere/demo.h5"],
          "the command: mpirun -np 2 FEDEM DECK -dem_friction 0.2 -shear_normal_stress 25000 -out_dir "
          "OUT/mu0.2_s25kPa, the options after -- last")
    rows = plot_shear.read_sweep_csv(os.path.join(out, "sweep.csv"))
    check(len(rows) == 6, f"sweep.csv: 6 rows (got {len(rows)})")
    ok = all(close(r["phi_peak_deg"], sweep_angles(r["friction"], r["sigma_kPa"], 0)[0], 1e-8)
             and close(r["sigma_n_kPa"], r["sigma_kPa"] + W_KPA, 1e-9) and r["particles"] == 6800
             and close(r["wall_seconds"], 12.5, 0) and r["seed"] == 0 for r in rows)
    check(ok, "sweep.csv: the runs' angles, sigma_n (platen + weight), particles and wall time")
    envs = plot_shear.read_envelopes_csv(os.path.join(out, "envelopes.csv"))
    for mu in (0.2, 0.68):
        e = [x for x in envs if x["friction"] == mu and x["kind"] == "peak"][0]
        check(close(e["c_kPa"], env_c(mu), 1e-6) and close(e["phi_deg"], env_phi(mu), 1e-6),
              f"envelopes.csv, mu {mu}: c {e['c_kPa']:.8f} (want {env_c(mu):g}) kPa, "
              f"phi {e['phi_deg']:.8f} (want {env_phi(mu):.8f}) deg")
        r = [x for x in envs if x["friction"] == mu and x["kind"] == "residual"][0]
        check(close(r["c_kPa"], 0.0, 1e-6) and close(r["phi_origin_deg"], env_phi(mu) - 3, 1e-6),
              f"envelopes.csv, mu {mu}: the cohesionless residual, phi {r['phi_origin_deg']:.6f} deg")
    check("tau = 1.36 kPa + sigma tan(" in text, "the envelopes printed")
    for png in ("shear_curves.png", "shear_peak_vs_friction.png", "shear_envelopes.png"):
        path = os.path.join(out, png)
        check(os.path.exists(path) and os.path.getsize(path) > 10000, f"{png} drawn")
    # Resuming.
    again = FakeRunner(sweep_angles)
    rc, text = quiet(sw.main, args, runner=again)
    check(rc == 0 and not again.commands, f"a second sweep runs nothing ({len(again.commands)} runs)")
    os.remove(os.path.join(out, "mu0.68_s50kPa", "summary.json"))
    again = FakeRunner(sweep_angles)
    rc, text = quiet(sw.main, args, runner=again)
    check(rc == 0 and len(again.commands) == 1 and option(again.commands[0], "-dem_friction") == "0.68",
          "a run without summary.json (interrupted) is run again, alone")
    # --dry-run: nothing run or written.
    out2 = os.path.join(tmp, "dry")
    never = FakeRunner(sweep_angles)
    rc, text = quiet(sw.main, ["--deck", deck, "--friction", "0,1", "--sigma", "50e3", "--out", out2,
                               "--fedem", fedem, "--dry-run"], runner=never)
    check(rc == 0 and not never.commands and not os.path.exists(out2) and text.count("would run:") == 2,
          "--dry-run: two commands printed, nothing run or written")
    rc, text = quiet(sw.main, args[:-3] + ["--dry-run"], runner=never)
    check(rc == 0 and not never.commands and "done before" in text and "Mohr-Coulomb" in text,
          "--dry-run on a finished sweep: collected and fitted, nothing run")
    # A reused folder holding another case.
    bad = os.path.join(tmp, "bad")
    os.makedirs(os.path.join(bad, "mu0.5_s50kPa"))
    FakeRunner(sweep_angles)(["-dem_friction", "0.4", "-shear_normal_stress", "50000", "-out_dir",
                              os.path.join(bad, "mu0.5_s50kPa")], None, os.path.join(bad, "mu0.5_s50kPa", "fedem.log"))
    rc, text = quiet(sw.main, ["--deck", deck, "--friction", "0.5", "--sigma", "50e3", "--out", bad,
                               "--fedem", fedem], runner=FakeRunner(sweep_angles))
    check(rc == 1 and "not 0.5" in text, "a folder holding a run of another friction: refused, exit 1")
    # A failed run: the others collected, exit 1.
    failing = FakeRunner(sweep_angles, fail_friction=0.4)
    out3 = os.path.join(tmp, "failing")
    rc, text = quiet(sw.main, ["--deck", deck, "--friction", "0.2,0.4", "--sigma", "50e3", "--out", out3,
                               "--fedem", fedem], runner=failing)
    check(rc == 1 and "did not consolidate" in text and len(plot_shear.read_sweep_csv(os.path.join(out3, "sweep.csv"))) == 1,
          "a failed run: exit 1 with fedem's error, the other run collected")
    check(not os.path.exists(os.path.join(out3, "mu0.4_s50kPa", "summary.json")), "the failed run left no summary.json")


def check_seeds(tmp, deck):
    out = os.path.join(tmp, "seeds")
    fedem = make_fedem(tmp, "fake-fedem", True)
    run = FakeRunner(sweep_angles)
    rc, text = quiet(sw.main, ["--deck", deck, "--friction", "0.68", "--sigma", "25e3,100e3", "--out", out,
                               "--fedem", fedem, "--seeds", "2"], runner=run)
    check(rc == 0 and len(run.commands) == 4, f"--seeds 2: 4 runs (got {len(run.commands)})")
    seeds = sorted((option(c, "-pack_seed"), option(c, "-pack_file")) for c in run.commands)
    want = sorted((str(k), os.path.join(os.path.abspath(out), f"packing_seed{k}.h5")) for k in (1, 2, 1, 2))
    check(seeds == want, "--seeds 2: -pack_seed k -pack_file OUT/packing_seed{k}.h5")
    check(os.path.isdir(os.path.join(out, "mu0.68_s25kPa_seed2")), "folders ..._seed{k}")
    rows = plot_shear.read_sweep_csv(os.path.join(out, "sweep.csv"))
    st = plot_shear.case_stats(rows, "phi_peak_deg")[(0.68, 25.0)]
    p1, p2 = sweep_angles(0.68, 25, 1)[0], sweep_angles(0.68, 25, 2)[0]
    check(close(st[0], 0.5 * (p1 + p2), 1e-8) and close(st[1], abs(p1 - p2) / math.sqrt(2), 1e-8) and st[2] == 2,
          f"case mean and SD over the packings ({st[0]:.4f} +- {st[1]:.4f})")
    check("+-" in text and "Per case" in text, "mean +- SD printed")
    envs = plot_shear.read_envelopes_csv(os.path.join(out, "envelopes.csv"))
    e = [x for x in envs if x["kind"] == "peak"][0]
    check(close(e["c_kPa"], env_c(0.68), 1e-6) and close(e["phi_deg"], env_phi(0.68), 1e-6) and e["n"] == 4,
          "the envelope over both packings' runs")
    rc, text = quiet(sw.main, ["--deck", deck, "--friction", "0.68", "--sigma", "25e3", "--out", out,
                               "--fedem", fedem, "--seeds", "2", "--", "-pack_seed", "3"], runner=run)
    check(rc == 2 and "-pack_seed" in text, "--seeds 2 with -pack_seed after --: refused")


def check_cli_errors(tmp, deck):
    tool = os.path.join(TOOLS, "shear_sweep.py")
    base = [sys.executable, tool, "--sigma", "50e3", "--out", os.path.join(tmp, "cli"), "--dry-run"]
    cases = [(["--deck", deck, "--friction", "0,zz"], "'zz' is not a number"),
             (["--deck", os.path.join(tmp, "nope.opts"), "--friction", "0"], "no such file"),
             (["--deck", deck, "--friction", "0", "--", "-dem_friction", "1"], "the tool sets it"),
             (["--deck", deck, "--friction", "0", "--fedem", make_fedem(tmp, "old-fedem", False)], None)]
    for extra, msg in cases:
        argv = base + extra
        if msg is None:  # the binary is probed, with --dry-run too
            msg = "lists no -shear_rate"
        r = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
        check(r.returncode != 0 and len(lines) == 1 and msg in lines[0],
              f"shear_sweep.py {' '.join(extra[-2:])}: exit {r.returncode}, one line: {lines[-1] if lines else ''}")
    tool = os.path.join(TOOLS, "plot_shear.py")
    r = subprocess.run([sys.executable, tool, os.path.join(tmp, "no-run")], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    check(r.returncode != 0 and len(r.stderr.strip().splitlines()) == 1, f"plot_shear.py on no folder: {r.stderr.strip()}")
    tool = os.path.join(TOOLS, "calibrate_friction.py")
    r = subprocess.run([sys.executable, tool, "--target", "41", "--sigma", "50e3", "--deck", deck,
                        "--lo", "1", "--hi", "0.5"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(r.returncode == 2 and "lo < hi" in r.stderr, f"calibrate_friction.py --lo 1 --hi 0.5: {r.stderr.strip()}")


def check_calibration(tmp, deck):
    target = 41.0
    true_mu = calib_mu(target)
    for tol, budget in ((0.5, 8), (0.05, 8)):
        calls = []

        def evaluate(mu):
            calls.append(mu)
            return [calib_phi(mu)]

        res, text = quiet(cf.calibrate, target, 0.2, 1.2, evaluate, tol, budget, {})
        a, b = res["bracket_friction"]
        pa, pb = res["bracket_phi_deg"]
        check(res["converged"] and len(calls) <= budget and target - pa <= tol and pb - target <= tol
              and a <= true_mu <= b,
              f"tol {tol}: converged in {len(calls)} runs (budget {budget}), bracket mu {a:g}-{b:g} "
              f"around {true_mu:.4f}, phi {pa:.3f}-{pb:.3f}")
        check(abs(res["friction"] - true_mu) <= res["uncertainty"] and
              close(res["uncertainty"], 0.5 * (b - a), 1e-12),
              f"tol {tol}: mu {res['friction']:.5f} +- {res['uncertainty']:.5f} (the bracket half-width) "
              f"holds {true_mu:.5f}")
    for tgt, end in ((15.0, "lower --lo"), (55.0, "raise --hi")):
        try:
            quiet(cf.calibrate, tgt, 0.2, 1.2, lambda m: [calib_phi(m)], 0.5, 8, {})
            msg = ""
        except cf.CalibrationError as e:
            msg = str(e)
        check(end in msg, f"target {tgt:g} deg outside the bracket refused: {msg}")
    # A noisy but monotonic phi: still brackets.
    wobble = lambda m: [calib_phi(m) + 0.2 * math.sin(40 * m)]  # noqa: E731
    res, _ = quiet(cf.calibrate, target, 0.2, 1.2, wobble, 0.5, 8, {})
    check(res["converged"], f"a wobbly phi(mu): converged, mu {res['friction']:.4f}")
    # The CLI with the fake runner: the files, the last line, the reuse.
    fedem = make_fedem(tmp, "fake-fedem", True)
    out = os.path.join(tmp, "calib")
    args = ["--target", "41", "--sigma", "50e3", "--deck", deck, "--out", out, "--fedem", fedem]
    run = FakeRunner(calib_angles)
    rc, text = quiet(cf.main, args, runner=run)
    last = text.strip().splitlines()[-1]
    m = re.match(r"^calibrated friction: ([0-9.]+) ± ([0-9.]+) \(target 41 deg at sigma 50 kPa\)$", last)
    check(rc == 0 and m is not None, f"the last line: {last}")
    check(m is not None and abs(float(m.group(1)) - true_mu) <= float(m.group(2)) + 1e-4,
          "the printed friction and uncertainty hold the true one")
    check("packing scatter not included" in text, "one packing: the output says the scatter is not included")
    with open(os.path.join(out, "calibration.json")) as f:
        doc = json.load(f)
    check(doc["converged"] and len(run.commands) <= 8 and doc["new_runs"] == len(run.commands)
          and doc["target_deg"] == 41 and doc["sigma_Pa"] == 50e3,
          f"calibration.json: converged, {doc['new_runs']} runs")
    check(all(os.path.exists(os.path.join(out, sw.case_name(p["friction"], 50e3), "summary.json"))
              for p in doc["points"]), "every point's run in the sweep's layout")
    again = FakeRunner(calib_angles)
    rc, text = quiet(cf.main, args, runner=again)
    check(rc == 0 and not again.commands and text.strip().splitlines()[-1] == last,
          f"a second calibration reuses every run ({len(again.commands)} runs), same result")
    rc, text = quiet(cf.main, args[:1] + ["55"] + args[2:], runner=FakeRunner(calib_angles))
    check(rc == 1 and "raise --hi" in text, "CLI: a target above phi(hi): exit 1, names --hi")
    # Starting from a sweep's runs in the same folder.
    shared = os.path.join(tmp, "shared")
    quiet(sw.main, ["--deck", deck, "--friction", "0.4,0.8", "--sigma", "50e3", "--out", shared, "--fedem", fedem],
          runner=FakeRunner(calib_angles))
    run = FakeRunner(calib_angles)
    rc, text = quiet(cf.main, ["--target", "41", "--sigma", "50e3", "--deck", deck, "--out", shared,
                               "--fedem", fedem], runner=run)
    frictions = [float(option(c, "-dem_friction")) for c in run.commands]
    check(rc == 0 and "bracket from the runs found: mu 0.4" in text and all(0.4 < f < 0.8 for f in frictions),
          f"the sweep's runs bracket it: no end run, {len(frictions)} runs inside (0.4, 0.8)")
    # Several packings: U = half-width + SD / slope.
    out = os.path.join(tmp, "calib3")
    run = FakeRunner(calib_angles)
    rc, text = quiet(cf.main, ["--target", "41", "--sigma", "50e3", "--deck", deck, "--out", out,
                               "--fedem", fedem, "--seeds", "3", "--max-runs", "8"], runner=run)
    with open(os.path.join(out, "calibration.json")) as f:
        doc = json.load(f)
    parts = doc["uncertainty_parts"]
    check(rc == 0 and len(run.commands) == 3 * doc["new_runs"] and close(parts["phi_sd_deg"], 0.3, 1e-9)
          and close(doc["uncertainty"], parts["bracket_half_width"] + 0.3 / parts["slope_deg_per_unit_friction"], 1e-12),
          f"--seeds 3: U = half-width {parts['bracket_half_width']:.4f} + SD 0.3 deg / slope "
          f"{parts['slope_deg_per_unit_friction']:.2f} = {doc['uncertainty']:.4f}")
    check("packing scatter" in text and "SD of phi over 3 packings" in text, "the output names the scatter part")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        deck = os.path.join(tmp, "shear.opts")
        with open(deck, "w") as f:
            f.write("-study shear\n")
        check_fits()
        check_lists()
        check_sweep(tmp, deck)
        check_seeds(tmp, deck)
        check_cli_errors(tmp, deck)
        check_calibration(tmp, deck)
    if FAILURES:
        print(f"\nFAILED: {len(FAILURES)} check(s)")
        return 1
    print("\nOK: every check passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
