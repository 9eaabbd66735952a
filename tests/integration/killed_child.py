"""A killed or hung child ends the run cleanly: the message names it and what happened,
the summary says failed, no process, shared-memory segment or socket of the run is left,
and the checkpoint written inside the stage before it (supervision.checkpoint_interval
of 1 s here) is whole. SIGINT and SIGTERM to the coupler stop the run as cleanly, as
"interrupted", after a checkpoint at the end of the current interval, which `cfddem
resume` continues from to the same end as a run never stopped."""
import glob
import json
import os
import signal
import subprocess
import time
import harness

args = harness.arguments()
checks = harness.Checks()


def pids_with(text):
    out = subprocess.run(["pgrep", "-f", text], capture_output=True, text=True).stdout.split()
    return [int(p) for p in out]


def descendants(pid):
    """Every process below `pid` (children, grandchildren such as MPI's orted)."""
    table = [line.split() for line in subprocess.run(["ps", "-eo", "pid=,ppid="], capture_output=True,
                                                     text=True).stdout.splitlines()]
    found, frontier = set(), {pid}
    while frontier:
        frontier = {int(c) for c, p in table if int(p) in frontier} - found
        found |= frontier
    return found


def alive(pid):
    try:
        os.kill(pid, 0)
        return command_name(pid) is not None
    except OSError:
        return False


def command_name(pid):
    try:
        with open(f"/proc/{pid}/comm") as f:
            return f.read().strip()
    except OSError:
        return None


def wait_until(ready, seconds=60):
    """Polls `ready` until it holds or `seconds` pass: on a loaded machine a run's set-up
    takes longer than a fixed pause."""
    deadline = time.time() + seconds
    while not ready() and time.time() < deadline:
        time.sleep(0.2)


def stage_begun(folder):
    try:
        with open(os.path.join(folder, "logs", "coupler.log")) as f:
            return "stage settle" in f.read()
    except OSError:
        return False


def kill_during_run(victim, executable, sig=signal.SIGKILL, expected=None, within=5):
    """Sends `sig` to the child `executable` during a run; the coupler must say `expected`."""
    expected = expected or f"{victim} was killed by signal 9"
    out = os.path.join(args.work, f"kill_{victim}_{sig}")
    cmd = [args.cfddem, "run", os.path.join(args.root, "cases/validation/settling.yaml"), "--out", out,
           "--set", "stages[0].duration=60", "--set", "supervision.reply_timeout=2",
           "--set", "supervision.checkpoint_interval=1"]
    coupler = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
    victim_pid = []
    deadline = time.time() + 30
    while not victim_pid and time.time() < deadline:
        time.sleep(0.5)
        victim_pid = [p for p in pids_with(out) if command_name(p) == executable]
    # Into its stride: a checkpoint inside the stage is there to be kept whole.
    wait_until(lambda: os.path.exists(os.path.join(out, "checkpoints", "in_stage", "coupler.json")))
    checks.true(f"{victim}: found running", bool(victim_pid))
    if not victim_pid:
        coupler.kill()
        return
    family = descendants(coupler.pid)
    os.kill(victim_pid[0], sig)
    killed_at = time.time()
    _, err = coupler.communicate(timeout=60)
    took = time.time() - killed_at
    checks.true(f"{victim}: coupler exits with 1", coupler.returncode == 1, f"(got {coupler.returncode})")
    checks.true(f"{victim}: ends within {within} s", took < within, f"({took:.1f} s)")
    checks.true(f"{victim}: message names the process and what happened", expected in err,
                f"(said: {err.strip()[-600:]})")
    checks.true(f"{victim}: message shows the tail of its log", "  | " in err)
    checks.true(f"{victim}: summary says failed", harness.summary(out)["status"] == "failed")
    time.sleep(0.5)
    left = [p for p in family if alive(p)]
    checks.true(f"{victim}: no process of the run left ({len(family)} were running)", not left,
                f"({[command_name(p) for p in left]})")
    checks.true(f"{victim}: no shared-memory segment left", not glob.glob(f"/dev/shm/cfddem-*-{coupler.pid}"))
    checks.true(f"{victim}: no socket left in the run folder", not glob.glob(os.path.join(out, "*.ipc")))
    checks.true(f"{victim}: the checkpoint inside the stage is whole", whole_checkpoint(out))


def whole_checkpoint(folder):
    """The newest checkpoint inside a stage has the DEM's restart, the fluid's state and
    the coupler's cursor, which names the stage."""
    where = os.path.join(folder, "checkpoints", "in_stage")
    try:
        with open(os.path.join(where, "coupler.json")) as f:
            cursor = json.load(f)
    except (OSError, ValueError):
        return False
    return cursor.get("stage") == "settle" and all(os.path.getsize(os.path.join(where, name)) > 0
                                                   for name in ("dem.restart", "fluid.state"))


def interrupt_run(sig, reference=None):
    """SIGINT or SIGTERM to the coupler stops the run after the current interval, with a
    checkpoint, cleanly; with a `reference` run, the resumed run ends where it does."""
    out = os.path.join(args.work, f"interrupt_{sig}")
    duration = "0.5" if reference else "60"
    cmd = [args.cfddem, "run", os.path.join(args.root, "cases/validation/settling.yaml"), "--out", out,
           "--set", f"stages[0].duration={duration}"]
    coupler = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 30
    while not any(command_name(p) == "cfd_native" for p in pids_with(out)) and time.time() < deadline:
        time.sleep(0.5)
    wait_until(lambda: stage_begun(out))
    time.sleep(1.0)  # some intervals into the stage
    family = descendants(coupler.pid)
    coupler.send_signal(sig)
    _, err = coupler.communicate(timeout=60)
    name = signal.Signals(sig).name
    checks.true(f"{name}: coupler exits with 1", coupler.returncode == 1, f"(got {coupler.returncode})")
    checks.true(f"{name}: says it was stopped by the signal, and how to go on",
                f"stopped by signal {int(sig)}" in err and "cfddem resume" in err, f"(said: {err.strip()[-300:]})")
    checks.true(f"{name}: wrote a checkpoint first", "checkpoint inside settle" in err and whole_checkpoint(out))
    checks.true(f"{name}: summary says interrupted", harness.summary(out)["status"] == "interrupted")
    time.sleep(0.5)
    left = [p for p in family if alive(p)]
    checks.true(f"{name}: no process of the run left", not left, f"({[command_name(p) for p in left]})")
    checks.true(f"{name}: no shared-memory segment left", not glob.glob(f"/dev/shm/cfddem-*-{coupler.pid}"))
    if not reference:
        return
    with open(os.path.join(out, "checkpoints", "in_stage", "coupler.json")) as f:
        checkpoint_time = json.load(f)["time"]
    p = subprocess.run([args.cfddem, "resume", out], capture_output=True, text=True, timeout=120)
    checks.true(f"{name}: resume completes", p.returncode == 0 and "resuming inside stage settle" in p.stderr,
                p.stderr[-800:])
    # Deterministic runs end alike however they start: the DEM's own clock shows it took up at the checkpoint.
    step = round(checkpoint_time / harness.summary(out)["stages"]["settle"]["timestep"])
    checks.true(f"{name}: the resumed DEM's clock starts at the checkpoint's step", harness.dem_start_step(out) == step,
                f"(step {harness.dem_start_step(out)}, checkpoint at step {step})")
    a, b = harness.series(reference, "settle"), harness.series(out, "settle")
    checks.true(f"{name}: resumed run has the reference's rows", len(a["time"]) == len(b["time"]))
    # Not bit for bit: after a restart LIGGGHTS takes the first step's drag at the full
    # step's velocity instead of the half step's, an O(dt / relaxation time) change.
    va, vb = a["particles.mean_velocity.z"], b["particles.mean_velocity.z"]
    worst = max(abs(x - y) for x, y in zip(va, vb)) / max(abs(va))
    checks.true(f"{name}: resumed settling velocity within 1e-3 of the run never stopped", worst < 1e-3,
                f"({worst:.1e})")


interrupt_run(signal.SIGINT)
rc, err, never_stopped = harness.run(args, "cases/validation/settling.yaml", os.path.join(args.work, "never_stopped"),
                                     "stages[0].duration=0.5")
checks.true("the run never stopped completes", rc == 0, err[-500:])
interrupt_run(signal.SIGTERM, never_stopped)
kill_during_run("dem_proc", "dem_proc")
kill_during_run("cfd_native", "cfd_native")
# A child that hangs (stopped, not dead) is caught by the reply timeout, 2 s here, whichever
# command it was stopped in (on a loaded machine the stage may not have got to 'advance').
kill_during_run("dem_proc", "dem_proc", signal.SIGSTOP, "dem_proc did not answer '", within=5)
checks.finish()
