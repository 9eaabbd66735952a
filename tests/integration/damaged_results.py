"""A damaged results file: a short quick programme (from the prepared_specimen fixture's
preparation) is killed (kill -9 of the coupler) inside its seepage, after a checkpoint
there. Its folder is copied twice: one copy is resumed as it is; in the other, results.h5
is cut short, as a disk that filled up from elsewhere leaves it (HDF5 will not open such a
file), and then resumed. In a third copy every byte of the file is overwritten with zeros,
so that nothing of it can be read.
Known answers: every damaged run completes; its damaged file is kept aside as
results.damaged.h5; the log says what could not be read, and each stage's summary which
of its rows were lost and in how many columns; the rows that were read, and every row
after the checkpoint, are those of the undamaged resume to the bit (both start from the
same checkpoint); the lost rows are NaN; the stages written before the cut are kept
whole; the stage summaries after the seepage are the undamaged resume's to the bit, for
the checkpoint, not the rows, carries what the stage actions need (the erosion rate's last
point); nothing of the run is left behind."""
import glob
import math
import os
import shutil
import signal
import subprocess
import time

import h5py
import harness

args = harness.arguments()
checks = harness.Checks()
shutil.rmtree(args.work, ignore_errors=True)
os.makedirs(args.work)
prepared = harness.prepared_specimen(args)
short = ["stages[seepage].duration=0.1", "stages[consolidate].duration=0.05", "stages[shear].duration=0.02", "confining_pressures=[100000]",
         "stages[seepage].seepage.hydraulic_gradient=3.2", "supervision.checkpoint_interval=2"] + harness.QUICK_SOFT_ARGS

# Killed inside the seepage once its checkpoint there has a few rows behind it.
killed = os.path.join(args.work, "killed")
cmd = [args.cfddem, "run", os.path.join(args.root, harness.QUICK_CASE), "--out", killed,
       "--from", prepared, "--stage", "confine"]
for s in short:
    cmd += ["--set", s]
coupler = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
deadline = time.time() + 200
while time.time() < deadline and coupler.poll() is None:
    cp = harness.in_stage_checkpoint(killed)
    if cp.get("stage") == "seepage" and cp.get("rows", 0) >= 5:
        break
    time.sleep(0.05)
checkpoint = harness.in_stage_checkpoint(killed)
coupler.send_signal(signal.SIGKILL)
coupler.wait()
time.sleep(1)
# Its segment stays until a run in this folder clears it; the copies resumed below are
# other folders, so the test clears it itself.
for name in glob.glob(f"/dev/shm/cfddem-*-{coupler.pid}"):
    os.remove(name)
rows_before = checkpoint.get("rows", 0)
checks.true("killed inside the seepage after a checkpoint there", checkpoint.get("stage") == "seepage" and rows_before >= 5,
            f"({checkpoint.get('stage')}, {rows_before} rows)")


def copy_of(label):
    folder = os.path.join(args.work, label)
    # Not the sockets the killed coupler left (a resume clears them).
    shutil.copytree(killed, folder, symlinks=True, ignore=shutil.ignore_patterns("*.ipc"))
    return folder


def cut_short(path):
    """As a full disk leaves it: the last 2 % of the writes missing, the file shorter than
    HDF5 recorded (the newest rows' chunks and the newest metadata are there)."""
    size = os.path.getsize(path)
    with open(path, "r+b") as f:
        f.truncate(int(size * 0.98))


def zeroed(path):
    size = os.path.getsize(path)
    with open(path, "r+b") as f:
        f.seek(0)
        f.write(b"\0" * size)


def resume(folder):
    p = subprocess.run([args.cfddem, "resume", folder], capture_output=True, text=True, timeout=300)
    return p.returncode, p.stderr


whole = copy_of("resumed")
damaged = {"cut_short": copy_of("cut_short"), "zeroed": copy_of("zeroed")}
for label, damage in (("cut_short", cut_short), ("zeroed", zeroed)):
    damage(os.path.join(damaged[label], "results.h5"))
rc, err = resume(whole)
checks.true("the undamaged copy resumes and completes", rc == 0 and harness.summary(whole)["status"] == "completed",
            err[-800:] if rc else "")


def series_of(folder):
    with h5py.File(os.path.join(folder, "results.h5"), "r") as f:
        return {stage: {name: f[f"stages/{stage}/series/{name}"][:] for name in f[f"stages/{stage}/series"]}
                for stage in f["stages"]}


def equal_or_lost(rows, expected, lost_before):
    """Every value is the expected one to the bit, or NaN in a row before `lost_before`."""
    return all((math.isnan(a) and i < lost_before) or a == b for i, (a, b) in enumerate(zip(rows, expected)))


reference_series = series_of(whole)
reference = harness.summary(whole)["stages"]
checks.true("the undamaged resume keeps no damaged file", not os.path.exists(os.path.join(whole, "results.damaged.h5")))

for label, folder in damaged.items():
    size = os.path.getsize(os.path.join(folder, "results.h5"))
    rc, err = resume(folder)
    summary = harness.summary(folder)
    checks.true(f"{label}: the resume completes", rc == 0 and summary["status"] == "completed", err[-800:] if rc else "")
    kept = os.path.join(folder, "results.damaged.h5")
    checks.true(f"{label}: the damaged file is kept aside as it was",
                os.path.exists(kept) and os.path.getsize(kept) == size)
    checks.true(f"{label}: the log says what could not be read", "could not be read whole" in err
                and "Unreadable: " in err, err[-800:] if "Unreadable: " not in err else "")
    stored = series_of(folder)
    seepage = stored["seepage"]
    expected = reference_series["seepage"]
    short = {n: next(i for i, v in enumerate(c) if math.isnan(v)) for n, c in seepage.items()
             if any(math.isnan(v) for v in c[:rows_before])}
    said = [w for w in summary["stages"]["seepage"].get("warnings", []) if "lost in" in w]
    if short:
        first = min(short.values())
        named = (f"rows {first}-{rows_before - 1} of {rows_before} were lost in" in said[0] and
                 (f"in {len(short)} of its" in said[0] or
                  ("every column" in said[0] and len(short) == len(seepage)))) if len(said) == 1 else False
    else:
        named = False
    checks.true(f"{label}: the seepage's summary says which rows, in how many columns, it lost", named,
                f"({len(short)} of {len(seepage)} columns with NaN rows from {min(short.values(), default=None)}; said {said})")
    checks.true(f"{label}: as many rows and columns as the undamaged resume",
                set(seepage) == set(expected) and all(len(seepage[n]) == len(expected[n]) for n in seepage),
                f"({len(seepage['time'])} rows, {len(expected['time'])})")
    checks.true(f"{label}: every row that was read, and every row after the checkpoint, is the undamaged resume's, "
                "to the bit; the lost ones are NaN",
                all(equal_or_lost(seepage[n], expected[n], rows_before) for n in seepage if n != "wall_time"))
    for stage in ("generate", "prepare", "confine"):
        warned = [w for w in summary["stages"][stage].get("warnings", []) if "lost in" in w]
        whole_kept = all(equal_or_lost(c, reference_series[stage][n], 0)
                         for n, c in stored.get(stage, {}).items() if n != "wall_time") and stage in stored
        if label == "cut_short":
            checks.true(f"cut_short: {stage}, written before the cut, is kept whole", whole_kept and not warned,
                        f"({warned})")
        else:
            checks.true(f"zeroed: {stage}'s summary says its rows were lost", len(warned) == 1, f"({warned})")
    for stage in ("consolidate_100kPa", "shear_100kPa"):
        final, expected_final = summary["stages"][stage]["final"], reference[stage]["final"]
        checks.true(f"{label}: {stage} ends as the undamaged resume, to the bit",
                    all(final[k] == expected_final[k] for k in expected_final if k != "wall_time"))
    checks.true(f"{label}: no process of the run left", not harness.processes_of(folder))
    checks.true(f"{label}: no socket left", not glob.glob(os.path.join(folder, "*.ipc")))
checks.finish()
