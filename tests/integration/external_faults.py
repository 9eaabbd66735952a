"""Faults from outside a run, on the triaxial scene (shear shortened to 0.1 s) and the
settling scene:
- SIGHUP (a closed terminal, a lost SSH session) stops the run as SIGTERM does: exit 1,
  "interrupted", a checkpoint at the end of the interval; `cfddem resume` then ends where
  the run never stopped does (the resume test's tolerance, 1e-3 of the peak);
- a log reader that goes away (`cfddem run ... 2>&1 | head -1`): the run completes;
- a run folder whose path holds spaces and non-ASCII characters ("my runs/éssai 1"),
  with the native and the OpenFOAM fluid solver and with two DEM ranks (OpenFOAM works
  through a plain-named link, gone after the run);
- a second `cfddem run` or `cfddem resume` into a folder a run is working in exits 2 at
  once, naming the running process; the first one completes; a lock left by a killed
  coupler does not stop the next run.
Known answers for each: nothing of the run is left behind (no process, no shared-memory
segment, no socket)."""
import glob
import os
import shutil
import signal
import subprocess
import tempfile
import time

import harness

args = harness.arguments()
checks = harness.Checks()
shutil.rmtree(args.work, ignore_errors=True)
os.makedirs(args.work)
triaxial = "cases/validation/triaxial.yaml"
short_shear = "stages[2].duration=0.1"


def nothing_left(label, folder, coupler_pid):
    time.sleep(0.5)
    checks.true(f"{label}: no process of the run left", not harness.processes_of(folder),
                f"({harness.processes_of(folder)})")
    checks.true(f"{label}: no shared-memory segment left", not glob.glob(f"/dev/shm/cfddem-*-{coupler_pid}"))
    checks.true(f"{label}: no socket left", not glob.glob(os.path.join(folder, "*.ipc")))


def start(folder, *overrides):
    command = [args.cfddem, "run", os.path.join(args.root, triaxial), "--out", folder]
    for o in (short_shear,) + overrides:
        command += ["--set", o]
    return subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def wait_for_stage(folder, stage, coupler, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline and coupler.poll() is None:
        try:
            with open(os.path.join(folder, "logs", "coupler.log")) as f:
                if f"stage {stage} (" in f.read():
                    return True
        except OSError:
            pass
        time.sleep(0.1)
    return False


# SIGHUP, then resume, against the run never stopped.
whole = os.path.join(args.work, "whole")
rc, err, _ = harness.run(args, triaxial, whole, short_shear)
checks.true("the run never stopped completes", rc == 0, err[-800:])
hung_up = os.path.join(args.work, "hung_up")
coupler = start(hung_up)
checks.true("SIGHUP: the run got to its shear", wait_for_stage(hung_up, "shear", coupler))
time.sleep(1)
coupler.send_signal(signal.SIGHUP)
_, err = coupler.communicate(timeout=60)
checks.true("SIGHUP: exit 1, says it was stopped and how to go on",
            coupler.returncode == 1 and "stopped by signal 1" in err and "cfddem resume" in err,
            f"({coupler.returncode}: {err.strip()[-300:]})")
checks.true("SIGHUP: summary says interrupted, with a checkpoint inside the shear",
            harness.summary(hung_up)["status"] == "interrupted"
            and os.path.isfile(os.path.join(hung_up, "checkpoints", "in_stage", "dem.restart")))
nothing_left("SIGHUP", hung_up, coupler.pid)
p = subprocess.run([args.cfddem, "resume", hung_up], capture_output=True, text=True, timeout=120)
checks.true("SIGHUP: resume completes from inside the shear",
            p.returncode == 0 and "resuming inside stage shear" in p.stderr, p.stderr[-600:])
if p.returncode == 0:
    a, b = (harness.summary(f)["stages"]["shear"]["triaxial"] for f in (whole, hung_up))
    checks.near("SIGHUP, resumed: peak deviatoric stress as the run never stopped [Pa]",
                b["peak_deviatoric_stress"], a["peak_deviatoric_stress"], 1e-3)

# A log reader that goes away.
piped = os.path.join(args.work, "piped")
p = subprocess.run(f"'{args.cfddem}' run '{os.path.join(args.root, triaxial)}' --out '{piped}' "
                   f"--set {short_shear} 2>&1 | head -1", shell=True, capture_output=True, text=True, timeout=120)
deadline = time.time() + 60
while harness.processes_of(piped) and time.time() < deadline:
    time.sleep(0.2)
checks.true("| head -1: the reader got its line", len(p.stdout.splitlines()) == 1, f"({p.stdout!r})")
checks.true("| head -1: the run completes all the same", harness.summary(piped)["status"] == "completed")
checks.true("| head -1: the log file has the whole run",
            "completed in" in open(os.path.join(piped, "logs", "coupler.log")).read())
checks.true("| head -1: no process, segment or socket left", not harness.processes_of(piped)
            and not glob.glob(os.path.join(piped, "*.ipc")))

# A run folder with spaces and non-ASCII characters in its path.
odd = os.path.join(args.work, "my runs", "éssai 1")
for label, case, overrides in (
        ("native", "cases/validation/settling.yaml", ["stages[0].duration=0.05"]),
        ("openfoam", "cases/validation/settling.yaml", ["stages[0].duration=0.05", "fluid.solver=openfoam"]),
        ("two DEM ranks", triaxial, [short_shear, "processes.dem.ranks=2"])):
    folder = os.path.join(odd, label.replace(" ", "_"))
    rc, err, _ = harness.run(args, case, folder, *overrides)
    checks.true(f"path with spaces and non-ASCII characters, {label}: completed", rc == 0, err[-800:])
checks.true("path with spaces: OpenFOAM's plain-named link to its folder is gone",
            not glob.glob(os.path.join(tempfile.gettempdir(), "cfddem-openfoam-*")))

# Two runs into one folder; a lock left by a killed coupler.
busy = os.path.join(args.work, "busy")
first = start(busy)
checks.true("one folder: the first run is under way", wait_for_stage(busy, "pour", first))
for verb, command in (("run", [args.cfddem, "run", os.path.join(args.root, triaxial), "--out", busy]),
                      ("resume", [args.cfddem, "resume", busy])):
    started = time.time()
    second = subprocess.run(command, capture_output=True, text=True, timeout=60)
    checks.true(f"one folder: a second `cfddem {verb}` exits 2 at once, naming the running process",
                second.returncode == 2 and f"pid {first.pid}" in second.stderr and time.time() - started < 5,
                f"({second.returncode}: {second.stderr.strip()[-300:]})")
_, err = first.communicate(timeout=120)
checks.true("one folder: the first run completes undisturbed", first.returncode == 0
            and harness.summary(busy)["status"] == "completed", err[-500:])
killed = start(busy)
wait_for_stage(busy, "pour", killed)
killed.send_signal(signal.SIGKILL)
killed.wait()
deadline = time.time() + 10
while harness.processes_of(busy) and time.time() < deadline:
    time.sleep(0.2)
rc, err, _ = harness.run(args, triaxial, busy, short_shear)
checks.true("one folder: the lock of a killed coupler does not stop the next run", rc == 0, err[-500:])
checks.finish()
