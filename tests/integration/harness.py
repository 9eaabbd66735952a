"""Shared helpers of the integration tests: run cfddem, read its results, compare
with the reference summaries in tests/reference/."""
import argparse
import glob
import json
import os
import signal
import subprocess
import sys
import time

import h5py
import numpy as np


def arguments(extra=None):
    p = argparse.ArgumentParser()
    p.add_argument("--cfddem", required=True)
    p.add_argument("--root", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--solver", help="fluid solver to run the scene with, instead of the case's")
    for name, kwargs in (extra or {}).items():
        p.add_argument(name, **kwargs)
    return p.parse_args()


def run(args, case, out, *overrides, timeout=280, start=None):
    """Runs `cfddem run` (with `start` = (run folder, stage): from that run's checkpoint at
    the end of that stage); returns (exit code, stderr text, run folder)."""
    cmd = [args.cfddem, "run", os.path.join(args.root, case), "--out", out]
    for o in overrides + tuple(perturbation(os.path.join(args.root, case), overrides)):
        cmd += ["--set", o]
    if start:
        cmd += ["--from", start[0], "--stage", start[1]]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stderr, out


# A reference value's spread is measured (scripts/reference_spread.py) over runs of its
# test with CFDDEM_PERTURB=k: every run's contact modulus and fluid viscosity changed by
# k 1e-8, as small a change as another machine's floating-point order could make in a
# chaotic scene (LIGGGHTS is given the modulus to 9 digits).
PERTURBATION = 1e-8
PERTURBED = {"dem.contact.youngs_modulus": ("dem", "contact", "youngs_modulus"), "fluid.viscosity": ("fluid", "viscosity")}


def perturbation(case, overrides):
    """The overrides CFDDEM_PERTURB asks for: each perturbed key's value in this run (the
    run's own override, else the case's) changed by k PERTURBATION."""
    k = int(os.environ.get("CFDDEM_PERTURB", "0"))
    if not k:
        return []
    import yaml
    with open(case) as f:
        spec = yaml.safe_load(f)
    if "case" in spec:  # a campaign programme names its case
        with open(spec["case"]) as f:
            spec = yaml.safe_load(f)
    given = dict(o.split("=", 1) for o in overrides if o.split("=", 1)[0] in PERTURBED)
    sets = []
    for key, path in PERTURBED.items():
        if path[0] == "fluid" and not spec.get("fluid"):
            continue
        node = spec
        for name in path[:-1]:
            node = node[name]
        # float(): YAML 1.1 reads 1.0e7 (no sign in the exponent) as a string.
        value = float(given.get(key, node.get(path[-1], 1.0e-3)))
        sets.append(f"{key}={value * (1 + k * PERTURBATION)!r}")
    return sets


def run_scene(args, case, *overrides):
    """Runs a scene that must complete; returns (checks, run folder). A failed run is
    reported with the end of cfddem's message and ends the test."""
    if args.solver:
        overrides += (f"fluid.solver={args.solver}",)
    rc, err, out = run(args, case, args.work, *overrides)
    checks = Checks()
    checks.true("run completed", rc == 0, err[-2000:] if rc else "")
    if rc:
        checks.finish()
    return checks, out


# The quick specimen before erosion, run once from scratch by the prepared_specimen test
# (a CTest fixture) and started from at the end of its preparation by the programme and
# campaign tests: generated and prepared once instead of once per run.
QUICK_CASE = "cases/quick/specimen.yaml"
# The tests drive the machinery (fixtures, campaigns, resumes, branches) on the quick
# specimen with the soft contacts of its generation in every stage: the later stages' own
# settings cost 4 and 8 times the steps, and what they change is measured in
# docs/convergence.md, not here.
QUICK_SOFT = {f"stages[{name}].dem": {"youngs_modulus": 2.0e8, "timestep": 4.0e-6}
              for name in ("prepare", "confine", "seepage", "consolidate", "shear")}
QUICK_SOFT_ARGS = [f"{key}={json.dumps(value)}" for key, value in QUICK_SOFT.items()]
QUICK_INTACT = ["stages[seepage].skip=true", "confining_pressures=[100000]", "stages[shear].duration=0.3"] + QUICK_SOFT_ARGS


def prepared_specimen(args):
    """The fixture's run folder, beside this test's work folder."""
    return os.path.join(os.path.dirname(args.work), "prepared_specimen", "intact")


def quick_programme(args):
    """A campaign programme of three quick specimens from the fixture's preparation (short
    seepage at i = 3.2 and 0.8, one before erosion; shear at 100 kPa); returns its path."""
    import yaml
    short = {"stages[seepage].duration": 0.15, "stages[shear].duration": 0.1, "confining_pressures": [100000], **QUICK_SOFT}
    path = os.path.join(args.work, "programme.yaml")
    with open(path, "w") as f:
        yaml.safe_dump({"case": os.path.join(args.root, QUICK_CASE), "specimens": [
            {"name": "strong", "set": {**short, "stages[seepage].seepage.hydraulic_gradient": 3.2}},
            {"name": "gentle", "set": {**short, "stages[seepage].seepage.hydraulic_gradient": 0.8}},
            {"name": "intact", "set": {**short, "stages[seepage].skip": True}},
        ], "from": {"run": prepared_specimen(args), "stage": "confine"}}, f)
    return path


def check_quick_campaign(checks, out):
    """What a finished campaign of quick_programme's three specimens must show: a completed
    row per specimen in campaign.csv, each erosion ratio its run's and between 0 and 1
    (below the critical gradient upwards a few fines leave, or none), and four times the
    gradient driving more flow, about twice as much (the drag grows
    faster than the velocity at these Reynolds numbers; k 10 against 5 cm/s in the
    programme test; the order of the erosion ratios at 0.15 s is not robust: each
    resumed specimen is its own packing). Returns the table's rows."""
    import csv
    with open(os.path.join(out, "campaign.csv")) as f:
        rows = {r["specimen"]: r for r in csv.DictReader(f)}
    checks.true("table: a completed row per specimen", sorted(rows) == ["gentle", "intact", "strong"]
                and all(r["status"] == "completed" for r in rows.values()))
    seepage = {n: summary(os.path.join(out, n))["stages"]["seepage"]["final"] for n in ("strong", "gentle")}
    for name, final in seepage.items():
        ratio = float(rows[name]["final_erosion_ratio"]) if name in rows else None
        checks.true(f"table: {name}'s erosion ratio is its run's, between 0 and 1",
                    ratio == final["erosion.ratio"] and 0 <= ratio < 1, f"({ratio} vs {final['erosion.ratio']})")
    flows = {n: final["seepage.flow_rate"] for n, final in seepage.items()}
    checks.true("the stronger gradient drives at least 1.4 times the flow", flows["strong"] > 1.4 * flows["gentle"] > 0,
                f"({flows['strong']:.3g} vs {flows['gentle']:.3g} m3/s)")
    return rows


def dem_start_step(folder):
    """The step LIGGGHTS's clock showed on its first thermo line after reading the run's
    first restart: where the DEM of a resumed run, or of one started from another's
    checkpoint, took up."""
    with open(os.path.join(folder, "logs", "dem_proc.log")) as f:
        lines = f.read().split("Reading restart file", 1)[-1].splitlines()
    header = next(i for i, line in enumerate(lines) if line.split()[:1] == ["Step"])
    return int(lines[header + 1].split()[0])


def reference_name(args, scene):
    """Each fluid solver keeps its own reference summary of a scene."""
    return f"{scene}_{args.solver}" if args.solver else scene


def processes_of(folder):
    """The running processes whose command line names `folder`, as {command name: [pids]}."""
    found = subprocess.run(["pgrep", "-f", folder], capture_output=True, text=True).stdout.split()
    names = {}
    for pid in found:
        try:
            with open(f"/proc/{pid}/comm") as f:
                names.setdefault(f.read().strip(), []).append(int(pid))
        except OSError:
            pass
    return names


def in_stage_checkpoint(folder):
    """The coupler's part of the run's checkpoint inside a stage ({} while there is none)."""
    try:
        with open(os.path.join(folder, "checkpoints", "in_stage", "coupler.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def summary(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)


def series(folder, stage):
    """The time series of one stage as a dict of numpy arrays."""
    with h5py.File(os.path.join(folder, "results.h5"), "r") as f:
        g = f[f"stages/{stage}/series"]
        return {k: g[k][:] for k in g}


def profiles(folder, stage):
    with h5py.File(os.path.join(folder, "results.h5"), "r") as f:
        g = f[f"stages/{stage}/profiles"]
        return {k: g[k][:] for k in g}


class Checks:
    """Collects named assertions and prints them; exits non-zero if any failed."""

    def __init__(self):
        self.failed = []
        self.skipped = []

    def skip(self, part, why):
        """An optional part this machine cannot run: said, and the test passes or fails on the rest."""
        print(f"SKIP  {part}: {why}")
        self.skipped.append(part)

    def near(self, name, value, expected, rel):
        ok = abs(value - expected) <= rel * abs(expected)
        self._report(ok, f"{name}: {value:.6g} vs {expected:.6g} (tolerance {rel:.1%})")

    def true(self, name, ok, detail=""):
        self._report(bool(ok), f"{name} {detail}")

    def _report(self, ok, text):
        print(("ok    " if ok else "FAIL  ") + text)
        if not ok:
            self.failed.append(text)

    def reference(self, scene, measured):
        """Compares measured numbers with tests/reference/<scene>.json, each within the
        tolerance kept beside it (three times its spread over perturbed runs, at least
        1e-5): a change in results shows up here even while the physics checks still
        pass, and so does a reference value that is no longer measured.
        CFDDEM_UPDATE_REFERENCE=1 rewrites the values instead, printing every one that
        moves; CFDDEM_RECORD_MEASURED=DIR writes what was measured to DIR/<scene>.json.
        CFDDEM_REFERENCE_STRICT=1 holds every value to 1e-9 instead: on the machine that
        recorded them, a change meant to keep results (a refactoring) must keep them all."""
        path = reference_path(scene)
        ref = read_reference(scene)
        if os.environ.get("CFDDEM_RECORD_MEASURED"):
            record = os.path.join(os.environ["CFDDEM_RECORD_MEASURED"], f"{scene}.json")
            os.makedirs(os.path.dirname(record), exist_ok=True)
            with open(record, "w") as f:
                json.dump(measured, f, indent=2, sort_keys=True)
            print(f"recorded {record}")
            return
        if os.environ.get("CFDDEM_UPDATE_REFERENCE"):
            # After a change that is meant to shift results: record the new numbers, and say what moved.
            for key in sorted(set(ref["values"]) | set(measured)):
                old, new = ref["values"].get(key), measured.get(key)
                if old != new:
                    change = f" ({(new - old) / abs(old):+.2%}, tolerance {ref['tolerance'].get(key, 0):.2g})" \
                        if old and new is not None else ""
                    print(f"reference {scene}.{key}: {old} -> {new}{change}")
            ref["values"] = measured
            write_reference(scene, ref)
            print(f"updated {path}; a new value needs its spread: python3 scripts/reference_spread.py {scene}")
            return
        for key, value in measured.items():
            if key not in ref["values"]:
                self._report(False, f"reference {scene}: no value for {key} (measured {value:.6g})")
            elif key not in ref["tolerance"]:
                self._report(False, f"reference {scene}: no tolerance for {key}: scripts/reference_spread.py measures it")
            else:
                tolerance = 1e-9 if os.environ.get("CFDDEM_REFERENCE_STRICT") else ref["tolerance"][key]
                self.near(f"reference {scene}.{key} (spread {ref['spread'][key]:.1e})", value, ref["values"][key],
                          tolerance)
        for key in sorted(set(ref["values"]) - set(measured)):
            self._report(False, f"reference {scene}: {key} ({ref['values'][key]:.6g}) is no longer measured")

    def finish(self):
        if self.failed:
            print(f"{len(self.failed)} check(s) failed")
            sys.exit(1)
        print("all checks passed" + (f"; skipped here: {', '.join(self.skipped)}" if self.skipped else ""))


def reference_path(scene):
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "reference", f"{scene}.json")


def read_reference(scene):
    """A scene's reference: its values, each value's relative spread over perturbed runs
    and its tolerance, and how the spread was measured."""
    ref = {"values": {}, "spread": {}, "tolerance": {}, "spread_of": ""}
    if os.path.exists(reference_path(scene)):
        with open(reference_path(scene)) as f:
            ref.update(json.load(f))
    return ref


def write_reference(scene, ref):
    with open(reference_path(scene), "w") as f:
        json.dump(ref, f, indent=2, sort_keys=True)
        f.write("\n")


def di_felice_total_force(d, n, slip, rho, mu):
    """The reference paper's eq. (5), written out independently of the C++ code."""
    re = np.maximum(n * rho * d * slip / mu, 1e-12)
    cd = (0.63 + 4.8 / np.sqrt(re)) ** 2
    chi = 3.7 - 0.65 * np.exp(-((1.5 - np.log10(re)) ** 2) / 2)
    return 0.125 * cd * rho * np.pi * d * d * slip * slip * n ** (1 - chi)


def fixed_bed_gradient(profile, z, d, superficial_velocity, rho, mu):
    """A bed's pressure gradient over its core (two grains in from its floor and its
    surface, where the layers are whole), measured as the slope of the pressure profile
    and predicted by Di Felice's law for a fixed bed from the core's porosity profile:
    each grain carries the total force at the interstitial slip U / n. Returns (measured,
    predicted, mean core porosity)."""
    porosity = profile["z.porosity"]
    bed = np.where(porosity < 0.6)[0]
    core = (z > z[bed[0]] + 2 * d) & (z < z[bed[-1]] - 2 * d)
    measured = -np.polyfit(z[core], profile["z.pressure"][core], 1)[0]
    n = porosity[core]
    grains_per_volume = (1 - n) / (np.pi * d ** 3 / 6)
    predicted = np.mean(grains_per_volume * di_felice_total_force(d, n, superficial_velocity / n, rho, mu))
    return measured, predicted, n.mean()


def bisect(f, lo, hi, iterations=200):
    """Root of f between lo and hi (SciPy is not among the project's packages)."""
    flo = f(lo)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        fm = f(mid)
        if (fm < 0) == (flo < 0):
            lo, flo = mid, fm
        else:
            hi = mid
    return 0.5 * (lo + hi)


def kill_a_rank(args, checks, label, case, sets, process):
    """Kills the last rank of `process` once the run has a checkpoint inside its stage: the run
    must fail at once, leaving nothing. Returns the run folder. The coupler must learn of it from
    mpirun's exit, within the default reply timeout (a short one could end the run on a slow
    machine before the kill)."""
    out = os.path.join(args.work, label)
    shm_before = set(glob.glob("/dev/shm/*"))
    coupler = subprocess.Popen([args.cfddem, "run", os.path.join(args.root, case), "--out", out,
                                *[w for x in sets for w in ("--set", x)]],
                               stderr=subprocess.PIPE, text=True)

    def ranks():
        return [pid for name, pids in processes_of(out).items() if name.startswith(process) for pid in pids]

    deadline = time.time() + 60
    while not (len(ranks()) >= 2 and os.path.isdir(os.path.join(out, "checkpoints", "in_stage"))) \
            and time.time() < deadline:
        time.sleep(0.2)
    time.sleep(1)
    victims = ranks()
    if len(victims) != 2:
        coupler.kill()
        checks.true(f"{label}: two {process} ranks were running", False,
                    f"({processes_of(out)}; the run said: {coupler.communicate()[1][-1500:]})")
        return out
    os.kill(max(victims), signal.SIGKILL)
    killed = time.time()
    _, err = coupler.communicate(timeout=60)
    checks.true(f"{label}: the run fails within 5 s", coupler.returncode == 1 and time.time() - killed < 5,
                f"({coupler.returncode}, {time.time() - killed:.1f} s: {err[-400:]})")
    time.sleep(1)
    checks.true(f"{label}: no mpirun or rank left", not processes_of(out), f"({processes_of(out)})")
    left = set(glob.glob("/dev/shm/*")) - shm_before
    checks.true(f"{label}: no segment and no MPI shared-memory file left", not left, f"({sorted(left)})")
    return out
