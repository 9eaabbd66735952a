"""Campaign: three specimens of the quick specimen (seepage at i = 3.2 and 0.8, and one
before erosion; short seepage and shear at 100 kPa) as a programme, each from the
prepared_specimen fixture's checkpoint at the end of preparation (the programme's
`from`), run two at a time by `cfddem campaign`, which is stopped with SIGTERM while they
run and then started again.
Known answers: the stop ends every run under way with a checkpoint and exit 1, leaving
no process behind; the second campaign keeps what completed, takes the interrupted runs
up again from their checkpoints, and then every specimen has completed, once; the table
has a row per specimen with its erosion ratio (its run's own) and friction angle, and the
stronger gradient drives at least 1.4 times the flow; the figures are written; a third campaign runs nothing. With --slurm it
writes a job array of three tasks whose task script, run here as Slurm would run it,
finds its specimen completed. Bad programmes exit 2 naming what is wrong."""
import math
import os
import re
import shutil
import signal
import subprocess
import time

import yaml
import harness

args = harness.arguments()
checks = harness.Checks()
shutil.rmtree(args.work, ignore_errors=True)
os.makedirs(args.work)
programme = harness.quick_programme(args)
out = os.path.join(args.work, "campaign")
command = [args.cfddem, "campaign", programme, "--out", out, "--jobs", "2"]


def status(name):
    try:
        return harness.summary(os.path.join(out, name))["status"]
    except (OSError, ValueError):
        return None


def couplers():
    found = subprocess.run(["pgrep", "-f", f"cfddem (run|resume) .*{out}"], capture_output=True, text=True)
    return found.stdout.split()


def in_seepage(name):
    try:
        with open(os.path.join(out, name, "logs", "coupler.log")) as f:
            return "stage seepage (" in f.read()
    except OSError:
        return False


# First campaign: stopped once both first specimens are well under way (in seepage).
first = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
deadline = time.time() + 120
while time.time() < deadline and first.poll() is None:
    if in_seepage("strong") and in_seepage("gentle"):
        break
    time.sleep(0.2)
time.sleep(1)
checks.true("campaign still running when stopped", first.poll() is None)
first.send_signal(signal.SIGTERM)
said, _ = first.communicate(timeout=120)
checks.true("stopped campaign exits 1 and says how to go on",
            first.returncode == 1 and "the same command goes on" in said, said[-800:])
checks.true("stopped campaign: its runs say interrupted", status("strong") == "interrupted"
            and status("gentle") == "interrupted", f"({status('strong')}, {status('gentle')})")
checks.true("stopped campaign: the third specimen never started", status("intact") is None)
checks.true("stopped campaign: no coupler left", not couplers(), f"({couplers()})")

# Second campaign: takes both up again, runs the third.
second = subprocess.run(command, capture_output=True, text=True, timeout=600)
checks.true("second campaign completes", second.returncode == 0, (second.stdout + second.stderr)[-1500:])
checks.true("second campaign resumed the interrupted specimens",
            "strong: resumed, completed" in second.stdout and "gentle: resumed, completed" in second.stdout,
            second.stdout[-600:])
checks.true("second campaign ran the third afresh", "intact: run, completed" in second.stdout)
for name in ("strong", "gentle"):
    with open(os.path.join(out, name, "logs", "coupler.log")) as f:
        log = f.read()
    checks.true(f"{name}: started from the prepared specimen, resumed from a checkpoint, not started over",
                "after its stage confine" in log and "info resume " in log and "stage generate (" not in log
                and "stage prepare (" not in log)
rows = harness.check_quick_campaign(checks, out)
checks.true("table: the specimen before erosion has no erosion ratio", rows["intact"]["final_erosion_ratio"] == "")
phis = [float(rows[n]["peak_friction_angle_100kPa"]) for n in rows]
checks.true("table: peak friction angles of a dense sand", all(25 < p < 70 for p in phis), f"({phis})")
# The gentle specimen's erosion (below the critical gradient: a few fines beside the
# screen) is a handful of grains, not a figure to hold to a relative tolerance.
checks.reference("campaign", {"strong.final_erosion_ratio": float(rows["strong"]["final_erosion_ratio"]),
                              **{f"{n}.peak_friction_angle_100kPa": float(rows[n]["peak_friction_angle_100kPa"]) for n in rows}})
for figure in ("fig05_erosion.png", "fig06_final_erosion.png", "fig13_friction_void.png", "table3.md"):
    checks.true(f"campaign wrote {figure}", os.path.getsize(os.path.join(out, figure)) > 0)
# Its report, a row per specimen linking to that specimen's own (the browser test, report.py,
# looks at both kinds), and the folder read back by the results package.
report = os.path.join(out, "report", "index.html")
linked = re.findall(r'href="\.\./([^/"]+)/report/index\.html"', open(report).read()) if os.path.isfile(report) else []
checks.true("campaign wrote its report, linking each specimen's own, which exists",
            sorted(linked) == sorted(rows) and all(os.path.isfile(os.path.join(out, n, "report", "index.html"))
                                                   for n in linked), f"({linked})")
import cfddem  # noqa: E402  (the package reads what the campaign wrote)
campaign = cfddem.open(out)
table = campaign.specimens
checks.true("the results package opens it as a campaign, its table campaign.csv's",
            isinstance(campaign, cfddem.Campaign) and sorted(table.index) == sorted(rows)
            and all(math.isclose(table.loc[n, "peak_friction_angle_100kPa"], float(rows[n]["peak_friction_angle_100kPa"]))
                    for n in rows), f"({campaign})")

third = subprocess.run(command, capture_output=True, text=True, timeout=120)
checks.true("third campaign keeps everything", third.returncode == 0 and third.stdout.count("completed before, kept") == 3,
            third.stdout[-500:])

# Slurm: the job array's script, one task run as Slurm would.
slurm = subprocess.run(command + ["--slurm", "--slurm-option=--time=2-00:00:00"], capture_output=True, text=True)
script = os.path.join(out, "campaign.slurm")
checks.true("--slurm writes the array and says how to submit it", slurm.returncode == 0 and "sbatch" in slurm.stdout
            and os.path.isfile(os.path.join(out, "analysis.slurm")), slurm.stdout + slurm.stderr)
with open(script) as f:
    text = f.read()
checks.true("job array: one task per specimen, the option passed on",
            "#SBATCH --array=0-2\n" in text and "#SBATCH --time=2-00:00:00\n" in text)
task = subprocess.run(["bash", script], env={**os.environ, "SLURM_ARRAY_TASK_ID": "1"}, capture_output=True,
                      text=True, timeout=120)
checks.true("array task 1 runs the second specimen, which completed before", task.returncode == 0
            and "gentle: completed before, kept" in task.stdout and "strong" not in task.stdout,
            task.stdout + task.stderr)

# Bad programmes: exit 2, naming the problem.
bad = {"no_specimens.yaml": {"case": "x.yaml"}, "twice.yaml": {
    "case": os.path.join(args.root, "cases/quick/specimen.yaml"), "specimens": [{"name": "a"}, {"name": "a"}]},
    "bad_key.yaml": {"case": os.path.join(args.root, "cases/quick/specimen.yaml"),
                     "specimens": [{"name": "a", "set": {"stages[seepage].seepage.hydraulic_gradien": 1}}]},
    "bad_from.yaml": {"case": os.path.join(args.root, "cases/quick/specimen.yaml"), "specimens": [{"name": "a"}],
                      "from": {"run": os.path.join(args.work, "no_such_run"), "stage": "prepare"}}}
# What each message must name: the file, and where in it what is wrong.
says = {"no_specimens.yaml": ["no_specimens.yaml: expected 'case' (a case file) and a non-empty list 'specimens'"],
        "twice.yaml": ["twice.yaml: specimens[1]: the name a is used twice"],
        "bad_key.yaml": ["specimen a: ", "unknown key 'stages[3].seepage.hydraulic_gradien'"],
        "bad_from.yaml": [f"bad_from.yaml: from.run: {os.path.join(args.work, 'no_such_run')} is not a run folder"]}
for name, content in bad.items():
    path = os.path.join(args.work, name)
    with open(path, "w") as f:
        yaml.safe_dump(content, f)
    p = subprocess.run([args.cfddem, "campaign", path, "--out", os.path.join(args.work, "bad")], capture_output=True,
                       text=True, timeout=60)
    checks.true(f"bad programme {name}: exit 2, naming what is wrong and where", p.returncode == 2
                and all(part in p.stderr for part in says[name]), f"({p.returncode}: {p.stderr.strip()[-300:]})")
checks.true("bad programmes ran nothing", not os.path.exists(os.path.join(args.work, "bad")))
checks.finish()
