"""Resume: the triaxial scene is run whole, and again with its coupler killed (kill -9)
during shear; `cfddem resume` continues it from the consolidation's checkpoint. Known
answers: the killed run's children end with it and its results file stays readable;
the resumed run completes every stage, leaves no shared-memory segment behind, and its
shear matches the whole run's (the restart carries positions, velocities, contact
history and wall positions; only the order of force sums may differ)."""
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
whole, cut = (os.path.join(args.work, name) for name in ("whole", "cut"))
shutil.rmtree(cut, ignore_errors=True)  # an earlier test's finished run would look done already
rc, err, _ = harness.run(args, case, whole)
checks.true("uninterrupted run completed", rc == 0, err[-1000:] if rc else "")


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


coupler = subprocess.Popen([args.cfddem, "run", os.path.join(args.root, case), "--out", cut],
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
deadline = time.time() + 120
while "consolidate" not in stages_done(cut) and time.time() < deadline and coupler.poll() is None:
    time.sleep(0.05)
time.sleep(0.5)  # well into the shear
coupler.send_signal(signal.SIGKILL)
coupler.wait()
killed_at = time.time()
while run_processes(cut) and time.time() < killed_at + 5:
    time.sleep(0.1)
checks.true("the killed coupler's children end within 5 s", not run_processes(cut), f"({run_processes(cut)})")
checks.true("the killed coupler's segment is still there (nobody removed it)", segments_of(coupler.pid))
checks.true("summary of the killed run lists the stages it finished", stages_done(cut) == ["pour", "consolidate"],
            f"({stages_done(cut)})")
with h5py.File(os.path.join(cut, "results.h5"), "r") as f:
    rows = len(f["stages/consolidate/series/time"])
checks.true("the killed run's results file opens, with the finished stage's rows", rows > 10, f"({rows} rows)")

p = subprocess.run([args.cfddem, "resume", cut], capture_output=True, text=True, timeout=300)
checks.true("resume completed", p.returncode == 0, p.stderr[-1500:] if p.returncode else "")
checks.true("resume started after the consolidation", "resuming after stage consolidate" in p.stderr)
summary = harness.summary(cut)
checks.true("resumed run: every stage, completed", summary["status"] == "completed"
            and list(summary["stages"]) == ["pour", "consolidate", "shear"], f"({summary['status']}, {list(summary['stages'])})")
checks.true("resume removed the killed coupler's segment, and left none of its own",
            not segments_of(coupler.pid) and not any(n.startswith("cfddem-") and n.rsplit("-", 1)[-1].isdigit()
                                                     and not os.path.exists(f"/proc/{n.rsplit('-', 1)[-1]}")
                                                     for n in os.listdir("/dev/shm")))
a, b = (harness.summary(f)["stages"]["shear"]["triaxial"] for f in (whole, cut))
for key in ("peak_friction_angle", "peak_deviatoric_stress", "final_volumetric_strain"):
    checks.near(f"resumed shear = uninterrupted shear: {key}", b[key], a[key], 1e-4)
s_whole, s_cut = harness.series(whole, "shear"), harness.series(cut, "shear")
checks.true("same number of shear rows", len(s_whole["time"]) == len(s_cut["time"]))

again = subprocess.run([args.cfddem, "resume", cut], capture_output=True, text=True, timeout=60)
checks.true("resuming a completed run: exit 2, says so", again.returncode == 2 and "nothing to resume" in again.stderr,
            f"({again.returncode}: {again.stderr.strip()[:200]})")
nowhere = subprocess.run([args.cfddem, "resume", args.work], capture_output=True, text=True, timeout=60)
checks.true("resuming a folder that is no run: exit 2, says so", nowhere.returncode == 2 and "no summary.json" in nowhere.stderr,
            f"({nowhere.returncode}: {nowhere.stderr.strip()[:200]})")
checks.finish()
