"""Resume: the triaxial scene is run whole, and again with its coupler killed (kill -9)
during shear, once after the consolidation's checkpoint and once after a checkpoint
inside the shear (supervision.checkpoint_interval of 1 s); `cfddem resume` continues
from the newest. Known answers: the killed run's children end with it and its results
file stays readable; the resumed run completes every stage, leaves no shared-memory
segment behind, and its shear matches the whole run's: the restart carries positions,
velocities, contact history and wall positions, the checkpoint inside the stage also the
servo's learnt stiffness and integral and the rows so far. What differs is the first
step after a restart: LIGGGHTS evaluates the velocity-dependent contact damping at the
full-step velocity instead of the half step (tolerance 1e-3 of the peak, measured 1e-5).
That a resume started from its checkpoint, and not over from the start (which, the runs
being deterministic, would end the same), is shown twice: the resumed LIGGGHTS's clock
starts at the checkpoint's step, and a run whose consolidation checkpoint is replaced by
that of another seed's run, before the resume, shears as that other run did."""
import json
import os
import shutil
import signal
import subprocess
import time

import h5py
import harness

args = harness.arguments()
checks = harness.Checks()
case = "cases/validation/triaxial.yaml"
whole = os.path.join(args.work, "whole")
rc, err, _ = harness.run(args, case, whole)
checks.true("uninterrupted run completed", rc == 0, err[-1000:] if rc else "")
other_seed = os.path.join(args.work, "other_seed")
rc, err, _ = harness.run(args, case, other_seed, "dem.particles[0].seed=32452843")
checks.true("uninterrupted run of another seed completed", rc == 0, err[-1000:] if rc else "")


def stages_done(folder):
    try:
        with open(os.path.join(folder, "summary.json")) as f:
            return list(json.load(f).get("stages", {}))
    except (OSError, ValueError):
        return []


def run_processes(folder):
    out = subprocess.run(["pgrep", "-f", folder], capture_output=True, text=True).stdout.split()
    return [p for p in out if int(p) != os.getpid()]


def segments_of(pid):
    """Shared-memory segments named after the coupler process `pid`."""
    return [name for name in os.listdir("/dev/shm") if name.startswith("cfddem-") and name.endswith(f"-{pid}")]


def kill_and_resume(label, inside, checkpoint_of=None):
    """Kills the coupler during shear (after a checkpoint inside it when `inside`) and resumes;
    with `checkpoint_of`, from that run's consolidation checkpoint put in place of its own.
    The resumed shear must be the one of the run whose checkpoint it started from."""
    folder = os.path.join(args.work, label)
    shutil.rmtree(folder, ignore_errors=True)
    extra = ["--set", "supervision.checkpoint_interval=1"] if inside else []
    coupler = subprocess.Popen([args.cfddem, "run", os.path.join(args.root, case), "--out", folder] + extra,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    if inside:
        while harness.in_stage_checkpoint(folder).get("stage") != "shear" and time.time() < deadline and coupler.poll() is None:
            time.sleep(0.05)
        time.sleep(0.3)  # past the checkpoint: rows and snapshots it has not seen are dropped
    else:
        while "consolidate" not in stages_done(folder) and time.time() < deadline and coupler.poll() is None:
            time.sleep(0.05)
        time.sleep(0.5)  # well into the shear
    checks.true(f"{label}: still running when killed", coupler.poll() is None)
    coupler.send_signal(signal.SIGKILL)
    coupler.wait()
    killed_at = time.time()
    while run_processes(folder) and time.time() < killed_at + 5:
        time.sleep(0.1)
    checks.true(f"{label}: the killed coupler's children end within 5 s", not run_processes(folder),
                f"({run_processes(folder)})")
    checks.true(f"{label}: the killed coupler's segment is still there (nobody removed it)", segments_of(coupler.pid))
    checks.true(f"{label}: summary of the killed run lists the stages it finished",
                stages_done(folder) == ["pour", "consolidate"], f"({stages_done(folder)})")
    with h5py.File(os.path.join(folder, "results.h5"), "r") as f:
        rows = len(f["stages/consolidate/series/time"])
        shear_rows = len(f["stages/shear/series/time"]) if "stages/shear/series/time" in f else 0
    checks.true(f"{label}: the killed run's results file opens, with the finished stage's rows", rows > 10,
                f"({rows} rows)")
    seen = harness.in_stage_checkpoint(folder)
    if inside:
        checks.true(f"{label}: the file has shear rows beyond those the checkpoint saw", shear_rows > seen.get("rows", 0),
                    f"({shear_rows} rows, checkpoint {seen.get('rows')})")

    if checkpoint_of:
        for name in ("consolidate.restart", "consolidate.restart.json"):
            shutil.copyfile(os.path.join(checkpoint_of, "checkpoints", name), os.path.join(folder, "checkpoints", name))
    # The resume is a coupler of its own: its segment is named after its pid (other tests'
    # couplers, killed on purpose while this one runs, are not this test's business).
    resumer = subprocess.Popen([args.cfddem, "resume", folder], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out, err = resumer.communicate(timeout=300)
    p = subprocess.CompletedProcess(resumer.args, resumer.returncode, out, err)
    checks.true(f"{label}: resume completed", p.returncode == 0, p.stderr[-1500:] if p.returncode else "")
    expected = f"resuming inside stage shear at t = {seen['time']:.6g} s" if inside else "resuming after stage consolidate"
    checks.true(f"{label}: resume started from the newest checkpoint", expected in p.stderr,
                f"(wanted '{expected}')")
    stages = harness.summary(checkpoint_of or whole)["stages"]
    into_shear = seen["time"] - stages["consolidate"]["final"]["time"] if inside else 0.0
    expected_step = stages["pour"]["steps"] + stages["consolidate"]["steps"] + round(into_shear / stages["shear"]["timestep"])
    checks.true(f"{label}: the resumed DEM's clock starts at the checkpoint's step", harness.dem_start_step(folder) == expected_step,
                f"(step {harness.dem_start_step(folder)}, the checkpoint's {expected_step})")
    summary = harness.summary(folder)
    checks.true(f"{label}: resumed run: every stage, completed", summary["status"] == "completed"
                and list(summary["stages"]) == ["pour", "consolidate", "shear"],
                f"({summary['status']}, {list(summary['stages'])})")
    left = segments_of(coupler.pid) + segments_of(resumer.pid)
    checks.true(f"{label}: resume removed the killed coupler's segment, and left none of its own", not left,
                f"({sorted(left)})")
    checks.true(f"{label}: no checkpoint inside a stage left once it completed",
                not os.path.exists(os.path.join(folder, "checkpoints", "in_stage")))
    source = checkpoint_of or whole
    a, b = (harness.summary(f)["stages"]["shear"]["triaxial"] for f in (source, folder))
    for key in ("peak_friction_angle", "peak_deviatoric_stress"):
        checks.near(f"{label}: resumed shear = uninterrupted shear of {os.path.basename(source)}: {key}", b[key], a[key],
                    1e-3)
    if checkpoint_of:
        own = harness.summary(whole)["stages"]["shear"]["triaxial"]["peak_deviatoric_stress"]
        checks.true(f"{label}: ... and not its own seed's (more than 1 % apart)",
                    abs(b["peak_deviatoric_stress"] - own) > 0.01 * own, f"({b['peak_deviatoric_stress']:.6g} vs {own:.6g} Pa)")
    checks.true(f"{label}: resumed shear = uninterrupted shear: final volumetric strain within 1e-5",
                abs(b["final_volumetric_strain"] - a["final_volumetric_strain"]) < 1e-5,
                f"({b['final_volumetric_strain']} vs {a['final_volumetric_strain']})")
    s_whole, s_cut = harness.series(source, "shear"), harness.series(folder, "shear")
    checks.true(f"{label}: same shear rows at the same times", len(s_whole["time"]) == len(s_cut["time"])
                and max(abs(x - y) for x, y in zip(s_whole["time"], s_cut["time"])) < 1e-9)
    q = s_whole["triaxial.deviatoric_stress"]
    worst = max(abs(x - y) for x, y in zip(q, s_cut["triaxial.deviatoric_stress"])) / max(q)
    checks.true(f"{label}: q along the shear within 1e-3 of the peak", worst < 1e-3, f"({worst:.2e})")
    return folder


cut = kill_and_resume("cut", inside=False)
kill_and_resume("cut_inside", inside=True)
kill_and_resume("swapped_checkpoint", inside=False, checkpoint_of=other_seed)

again = subprocess.run([args.cfddem, "resume", cut], capture_output=True, text=True, timeout=60)
checks.true("resuming a completed run: exit 2, says so", again.returncode == 2 and "nothing to resume" in again.stderr,
            f"({again.returncode}: {again.stderr.strip()[:200]})")
nowhere = subprocess.run([args.cfddem, "resume", args.work], capture_output=True, text=True, timeout=60)
checks.true("resuming a folder that is no run: exit 2, says so", nowhere.returncode == 2 and "no summary.json" in nowhere.stderr,
            f"({nowhere.returncode}: {nowhere.stderr.strip()[:200]})")
checks.finish()
