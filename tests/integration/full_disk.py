"""A full disk: the triaxial scene runs in a small tmpfs mounted by the test (skipped,
exit 77, where it cannot mount one), which a ballast file fills once the run has a
checkpoint inside its shear, leaving it less room than a checkpoint and its reserve for
rows. Known answers: the run ends with exit 1 and a message that says how much room it
lacks, leaves no process, shared-memory segment or socket, and its results file still
opens; once the ballast is removed, `cfddem resume` completes the run from its newest
checkpoint."""
import glob
import json
import os
import shutil
import subprocess
import sys
import time

import h5py
import harness

args = harness.arguments()
checks = harness.Checks()
shutil.rmtree(args.work, ignore_errors=True)
disk = os.path.join(args.work, "disk")
os.makedirs(disk)
if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=32m", "tmpfs", disk], capture_output=True).returncode != 0:
    print("skipped: this machine does not let the test mount a tmpfs")
    sys.exit(77)


def fill(path, leave):
    """Writes until the disk has `leave` bytes free, or less."""
    block = b"\0" * 65536
    with open(path, "wb", buffering=0) as f:
        try:
            while shutil.disk_usage(disk).free > leave + len(block):
                f.write(block)
        except OSError:
            pass


try:
    run = os.path.join(disk, "run")
    coupler = subprocess.Popen([args.cfddem, "run", os.path.join(args.root, "cases/validation/triaxial.yaml"),
                                "--out", run, "--set", "supervision.checkpoint_interval=1"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and coupler.poll() is None:
        try:
            with open(os.path.join(run, "checkpoints", "in_stage", "coupler.json")) as f:
                if json.load(f).get("stage") == "shear":
                    break
        except (OSError, ValueError):
            pass
        time.sleep(0.1)
    ballast = os.path.join(disk, "ballast")
    # Room for a few rows, not for the reserve the run keeps for its rows and checkpoints.
    fill(ballast, 1_000_000)
    _, err = coupler.communicate(timeout=120)
    checks.true("full disk: the run ends with exit 1 and says what it could not write",
                coupler.returncode == 1 and "MB free on its disk" in err,
                f"({coupler.returncode}: {err.strip()[-400:]})")
    time.sleep(0.5)
    checks.true("full disk: no process of the run left", not harness.processes_of(run), f"({harness.processes_of(run)})")
    checks.true("full disk: no shared-memory segment left", not glob.glob(f"/dev/shm/cfddem-*-{coupler.pid}"))
    checks.true("full disk: no socket left", not glob.glob(os.path.join(run, "*.ipc")))
    try:
        with h5py.File(os.path.join(run, "results.h5"), "r") as f:
            rows = len(f["stages/consolidate/series/time"])
        checks.true("full disk: the results file opens, with the stages before", rows > 0, f"({rows} rows)")
    except OSError as e:
        checks.true("full disk: the results file opens", False, f"({e})")
    os.remove(ballast)
    p = subprocess.run([args.cfddem, "resume", run], capture_output=True, text=True, timeout=300)
    checks.true("full disk, space freed: resume completes from inside the shear", p.returncode == 0
                and "resuming inside stage shear" in p.stderr and harness.summary(run)["status"] == "completed",
                p.stderr[-800:])
finally:
    subprocess.run(["umount", disk])
checks.finish()
