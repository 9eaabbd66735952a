"""A real Slurm: the test starts a single-node Slurm on this machine (munged, slurmctld and
slurmd of Debian's munge and slurm-wlm, configured in a temporary folder, on localhost),
writes `cfddem campaign --slurm` for three specimens of the quick specimen (from the
prepared_specimen fixture's confinement checkpoint, short seepage and shear), submits the
job array and the analysis job after it as the campaign says, and waits for both.
Known answers, as the local campaign test: every specimen completed, once, each in its
own array task; the table has a row per specimen with its run's erosion ratio; the
stronger gradient drives more flow; the figures and table3.md are written by the
analysis job, which ran after the array. Skipped (77) where the packages are missing
(scripts/packages-test.txt, which scripts/run_tests.sh installs) or the daemons do not
start."""
import os
import shutil
import socket
import subprocess
import sys
import time

import harness

args = harness.arguments()
checks = harness.Checks()
shutil.rmtree(args.work, ignore_errors=True)
os.makedirs(args.work)
missing = [p for p in ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue") if not shutil.which(p)]
if missing:
    print(f"skipped: {', '.join(missing)} not installed (Debian's munge and slurm-wlm; scripts/packages-test.txt)")
    sys.exit(77)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# The daemons' own folder: short, owner-only, outside the run folders.
cluster = os.path.join(args.work, "cluster")
sock = os.path.join(cluster, "sock")
for d in ("state", "spool", "munge", "sock"):
    os.makedirs(os.path.join(cluster, d))
os.chmod(os.path.join(cluster, "munge"), 0o700)
os.chmod(sock, 0o755)
host = socket.gethostname()
conf = os.path.join(cluster, "slurm.conf")
with open(conf, "w") as f:
    f.write(f"""ClusterName=cfddemtest
SlurmctldHost={host}
SlurmUser=root
SlurmdUser=root
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
AuthType=auth/munge
AuthInfo=socket={sock}/munge.socket
CredType=cred/munge
StateSaveLocation={cluster}/state
SlurmdSpoolDir={cluster}/spool
SlurmctldPidFile={cluster}/slurmctld.pid
SlurmdPidFile={cluster}/slurmd.pid
SlurmctldLogFile={cluster}/slurmctld.log
SlurmdLogFile={cluster}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName={host} CPUs={os.cpu_count()} State=UNKNOWN
PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP
""")
env = {**os.environ, "SLURM_CONF": conf}
key = os.path.join(cluster, "munge", "munge.key")


def daemon_pids():
    pids = []
    for name in ("munge/munged.pid", "slurmctld.pid", "slurmd.pid"):
        try:
            with open(os.path.join(cluster, name)) as f:
                pids.append(int(f.read().split()[0]))
        except (OSError, ValueError, IndexError):
            pass
    return pids


def stop_cluster():
    subprocess.run(["scancel", "--user", "root"], env=env, capture_output=True)
    for pid in daemon_pids():
        try:
            os.kill(pid, 15)
        except OSError:
            pass


started = subprocess.run(["mungekey", "-c", "-k", key], capture_output=True).returncode == 0 and \
    subprocess.run(["munged", f"--key-file={key}", f"--socket={sock}/munge.socket",
                    f"--pid-file={cluster}/munge/munged.pid", f"--log-file={cluster}/munge/munged.log",
                    f"--seed-file={cluster}/munge/seed"], capture_output=True).returncode == 0
for daemon in ("slurmctld", "slurmd"):
    started = started and subprocess.run([daemon], env=env, capture_output=True).returncode == 0
deadline = time.time() + 30
while started and time.time() < deadline:
    state = subprocess.run(["sinfo", "-h", "-o", "%t"], env=env, capture_output=True, text=True).stdout.strip()
    if state == "idle":
        break
    time.sleep(0.5)
else:
    print("skipped: the Slurm daemons did not start here (see", cluster, ")")
    stop_cluster()
    sys.exit(77)

try:
    programme = harness.quick_programme(args)
    out = os.path.join(args.work, "campaign")
    written = subprocess.run([args.cfddem, "campaign", programme, "--out", out, "--slurm"], capture_output=True,
                             text=True, timeout=120)
    submit = written.stdout.strip().splitlines()[-1].strip() if written.returncode == 0 else ""
    checks.true("--slurm writes the array and the submission line", "sbatch --parsable" in submit,
                written.stdout + written.stderr)
    submitted = subprocess.run(["bash", "-c", submit], env=env, capture_output=True, text=True, timeout=60)
    checks.true("the array and the analysis job are accepted", submitted.returncode == 0,
                submitted.stdout + submitted.stderr)
    deadline = time.time() + 900
    while time.time() < deadline:
        queue = subprocess.run(["squeue", "-h"], env=env, capture_output=True, text=True).stdout.strip()
        if not queue:
            break
        time.sleep(2)
    checks.true("every job left the queue", not queue, f"({queue})")

    statuses = {n: harness.summary(os.path.join(out, n))["status"] for n in ("strong", "gentle", "intact")
                if os.path.isfile(os.path.join(out, n, "summary.json"))}
    checks.true("every specimen completed", statuses == {n: "completed" for n in ("strong", "gentle", "intact")},
                f"({statuses})")
    logs = sorted(f for f in os.listdir(out) if f.startswith("slurm-") and not f.startswith("slurm-analysis"))
    checks.true("one log per array task", len(logs) == 3, f"({logs})")
    for name in ("strong", "gentle"):
        with open(os.path.join(out, name, "logs", "coupler.log")) as f:
            log = f.read()
        checks.true(f"{name}: run once, from the prepared specimen", log.count("info run ") == 1
                    and "after its stage confine" in log and "stage generate (" not in log)
    harness.check_quick_campaign(checks, out)  # the analysis job's table
    table = os.path.join(out, "table3.md")
    checks.true("the analysis job wrote the figures and table3.md after the array",
                all(os.path.getsize(os.path.join(out, f)) > 0 for f in ("fig05_erosion.png", "table3.md"))
                and os.path.getmtime(table) >= max(os.path.getmtime(os.path.join(out, n, "summary.json"))
                                                   for n in ("strong", "gentle", "intact")))
finally:
    stop_cluster()
checks.finish()
