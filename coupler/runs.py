"""What cfddem's Python subcommands share: one run of a case into its folder (or an
interrupted one taken up again), its status, and stopping the runs under way."""
import fcntl
import json
import pathlib
import signal
import subprocess
import threading
import time

CFDDEM = pathlib.Path(__file__).resolve().parent / "cfddem"

_running = set()  # the cfddem processes under way
_lock = threading.Lock()
stopping = threading.Event()


def status_of(folder):
    """The run's status from its summary.json ('completed', 'failed', ...), or None."""
    try:
        return json.loads((folder / "summary.json").read_text()).get("status")
    except (OSError, ValueError):
        return None


def set_arguments(overrides):
    """--set KEY=VALUE for each (key, value)."""
    return [a for key, value in overrides for a in ("--set", f"{key}={value}")]


def input_error(case, overrides):
    """`cfddem check`'s message when the case with `overrides` is bad input (exit 2), else
    None: a crossed stability limit (exit 1) is no reason not to run it."""
    p = subprocess.run([str(CFDDEM), "check", str(case)] + set_arguments(overrides), capture_output=True, text=True)
    return p.stderr.strip() if p.returncode not in (0, 1) else None


def run_case(case, folder, overrides, label, resume=True, start=None):
    """Runs `case` into `folder` with `overrides` [(key, value)], its output in
    FOLDER.log beside the folder; with `start` (run folder, stage label) from that run's
    checkpoint at the end of that stage (`cfddem run --from`). A completed run is kept;
    an interrupted or failed one is taken up again with `cfddem resume` when `resume`,
    else run afresh. Returns the run's status afterwards ('skipped' when another process
    holds the folder)."""
    folder.parent.mkdir(parents=True, exist_ok=True)
    with open(folder.parent / f"{folder.name}.lock", "w") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            print(f"{label}: another campaign or sweep is running it, skipped", flush=True)
            return "skipped"
        before = status_of(folder)
        if before == "completed":
            print(f"{label}: completed before, kept", flush=True)
            return before
        if resume and before is not None and (folder / "case.yaml").is_file():
            command, verb = [str(CFDDEM), "resume", str(folder)], "resumed"
        else:
            command, verb = [str(CFDDEM), "run", str(case), "--out", str(folder)] + set_arguments(overrides), "run"
            if start:
                command += ["--from", str(start[0]), "--stage", start[1]]
        if stopping.is_set():
            return before or "not started"
        started = time.monotonic()
        with open(folder.parent / f"{folder.name}.log", "a") as log:
            # Its own session: a terminal's Ctrl-C reaches it once, through stop_all. It
            # holds the folder's lock while it lives, even should this process die.
            process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                                       pass_fds=(lock.fileno(),))
            with _lock:
                _running.add(process)
            code = process.wait()
            with _lock:
                _running.discard(process)
        after = status_of(folder) or "failed"
        print(f"{label}: {verb}, {after}" + ("" if code == 0 else f" (exit {code}, see {folder}/logs)") +
              f" in {time.monotonic() - started:.0f} s", flush=True)
        return after


def stop_all(sig, _frame=None):
    """Passes SIGINT or SIGTERM on to every run under way (each stops after its current
    interval with a checkpoint) and starts no new one."""
    stopping.set()
    with _lock:
        for process in _running:
            process.send_signal(sig)


def stop_on_signals():
    signal.signal(signal.SIGINT, stop_all)
    signal.signal(signal.SIGTERM, stop_all)
