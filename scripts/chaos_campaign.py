#!/usr/bin/python3
"""Faults at moments nobody chose: a campaign run undisturbed, then run again while this
driver sends, at random moments from a seed it prints, SIGKILL or SIGSTOP-then-SIGCONT to
a randomly chosen process of a specimen's run (its coupler, dem_proc or one of its DEM
ranks, the fluid process), and takes the campaign up again with the same command until
every specimen has completed. A campaign that completes before the faults are all sent
is followed by a fresh one (DIR/disturbed_2, ...) until they are. It reports the faults
sent and the resumes, compares every specimen of every round with the undisturbed run,
and checks that nothing is left behind.

    python3 scripts/chaos_campaign.py PROGRAMME --out DIR [--faults 50] [--seed S]
        [--jobs 1] [--gap 3,8] [--pause 0.5,2] [--tolerances tests/reference/campaign.json]
        [--headline final_erosion_ratio,peak_friction_angle_100kPa]

What "the same results" means: a stage that ran to its end before the specimen's first
take-up ran once, from the same start, as in the undisturbed run, and must be equal to
the bit in every value of its summary (a SIGSTOP changes nothing). A stage taken up from a
checkpoint, and every stage after it, is not: after a restart LIGGGHTS takes the first
step's velocity-dependent forces at the full step's velocity, a change the packing's chaos
amplifies as it amplifies a 1e-8 change of the contact modulus. Their headline values
(campaign.csv's erosion ratio and peak friction angles) are held to the tolerances of that
spread (`--tolerances`: a reference summary whose keys are SPECIMEN.COLUMN, tolerance
relative; measured by scripts/reference_spread.py for the quick programme).
Writes DIR/chaos.json; exit 0 when every specimen completed and compared, 1 otherwise."""
import argparse
import csv
import fcntl
import glob
import json
import os
import pathlib
import random
import signal
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent


def campaign_command(cfddem, programme, out, jobs):
    return [str(cfddem), "campaign", str(programme), "--out", str(out), "--jobs", str(jobs)]


def run_processes(specimen_folder):
    """{pid: role} of the processes of one specimen's run (not the campaign's own)."""
    found = {}
    needle = str(specimen_folder.resolve()) + "/"
    for cmdline in glob.glob("/proc/[0-9]*/cmdline"):
        try:
            with open(cmdline, "rb") as f:
                words = [w.decode(errors="replace") for w in f.read().split(b"\0") if w]
        except OSError:
            continue
        if not words or not any(needle in w + "/" for w in words):
            continue
        name = os.path.basename(words[0])
        role = {"dem_proc": "dem_proc", "cfd_native": "fluid", "cfd_openfoam": "fluid"}.get(name)
        if name == "cfddem" and len(words) > 1 and words[1] in ("run", "resume"):
            role = "coupler"
        if role:
            found[int(cmdline.split("/")[2])] = role
    ranks = sorted(p for p, r in found.items() if r == "dem_proc")
    if len(ranks) > 1:
        found.update({p: f"DEM rank {k}" for k, p in enumerate(ranks)})
    return found


def signal_quietly(pid, sig):
    try:
        os.kill(pid, sig)
        return True
    except ProcessLookupError:
        return False


def statuses(out, names):
    table = out / "campaign.csv"
    if not table.is_file():
        return {}
    with open(table) as f:
        return {r["specimen"]: r for r in csv.DictReader(f) if r["specimen"] in names}


def disturb(args, folder, names, rng, log, faults):
    """Runs the campaign into `folder` under faults (appended to `faults`) until every
    specimen completed; returns how often the campaign was started."""
    starts = 0
    command = campaign_command(args.cfddem, args.programme, folder, args.jobs)
    while True:
        starts += 1
        log(f"campaign start {starts}")
        campaign = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        while campaign.poll() is None:
            if len(faults) >= args.faults:
                campaign.wait()
                break
            time.sleep(rng.uniform(*args.gap))
            targets = {(n, p): r for n in names for p, r in run_processes(folder / n).items()}
            if not targets or campaign.poll() is not None:
                continue
            (name, pid), role = rng.choice(sorted(targets.items()))
            kind = rng.choice(("SIGKILL", "SIGSTOP"))
            if kind == "SIGKILL":
                sent = signal_quietly(pid, signal.SIGKILL)
                pause = 0.0
            else:
                pause = rng.uniform(*args.pause)
                sent = signal_quietly(pid, signal.SIGSTOP)
                time.sleep(pause)
                signal_quietly(pid, signal.SIGCONT)
            if sent:
                faults.append({"at": time.monotonic(), "round": folder.name, "specimen": name, "process": role,
                               "signal": kind, "pause": round(pause, 2)})
                log(f"fault {len(faults)}: {kind}{f' for {pause:.1f} s' if pause else ''} to {name}'s {role}")
        done = statuses(folder, names)
        if len(done) == len(names) and all(r["status"] == "completed" for r in done.values()):
            return starts
        if starts > args.faults + 10:
            raise RuntimeError(f"the campaign did not complete after {starts} starts")


def take_ups(folder, resumes_only=True):
    """Where a specimen's run was taken up from a checkpoint, in order, from its coupler
    log: (stage, 'inside' or 'after'). `resumes_only`: those of `cfddem resume` alone (a
    run from another's checkpoint also starts after a stage)."""
    found, resuming = [], False
    try:
        lines = open(folder / "logs" / "coupler.log", errors="replace").read().splitlines()
    except OSError:
        return found
    for line in lines:
        if " info run " in line or " info resume " in line:
            resuming = " info resume " in line
        for how in ("inside", "after"):
            marker = f"resuming {how} stage "
            if marker in line and (resuming or not resumes_only):
                found.append((line.split(marker)[1].split()[0], how))
    return found


def compare(args, folder, names, tolerances):
    """Per specimen of the campaign in `folder`: the stages equal to the bit, and the
    headline values of the rest against the tolerance of the programme's chaos."""
    report, ok = {}, True
    calm, disturbed = statuses(args.out / "undisturbed", names), statuses(folder, names)
    for name in names:
        a = json.load(open(args.out / "undisturbed" / name / "summary.json"))["stages"]
        b = json.load(open(folder / name / "summary.json"))["stages"]
        order = list(a)
        ups = take_ups(folder / name)
        # A take-up after stage S first changes the stage that follows S, unless the
        # undisturbed run started there from the same checkpoint (a programme's `from`).
        starts = set(take_ups(args.out / "undisturbed" / name, resumes_only=False))
        touched = [order.index(s) + (1 if how == "after" else 0) for s, how in ups
                   if s in order and (s, how) not in starts]
        first = min(touched, default=len(order))
        exact = order[:first]
        unequal = [f"{s}.{k}" for s in exact for k, v in a[s]["final"].items()
                   if k != "wall_time" and b[s]["final"].get(k) != v]
        headline = {}
        for column in args.headline:
            x, y = calm[name].get(column, ""), disturbed[name].get(column, "")
            if x in ("", "nan") or first == len(order):
                continue
            difference = abs(float(y) - float(x)) / abs(float(x)) if float(x) else abs(float(y))
            tolerance = tolerances.get(f"{name}.{column}")
            headline[column] = {"undisturbed": float(x), "disturbed": float(y), "difference": difference,
                                "tolerance": tolerance, "ok": tolerance is not None and difference <= tolerance}
        bitwise = all(calm[name].get(c) == disturbed[name].get(c) for c in calm[name] if c != "wall_time")
        passed = not unequal and all(h["ok"] for h in headline.values()) and (first < len(order) or bitwise)
        ok &= passed
        report[name] = {"take_ups": ups, "stages_equal_to_the_bit": exact, "unequal_values": unequal[:10],
                        "stages_after_a_take_up": order[first:], "headline": headline, "ok": passed}
    return report, ok


def leftovers(out, names):
    """What a campaign may leave: processes of its runs, segments, sockets, held locks."""
    left = []
    for n in names:
        left += [f"process {p} ({r}) of {n}" for p, r in run_processes(out / n).items()]
    left += [f"socket {s}" for s in glob.glob(str(out / "*" / "*.ipc"))]
    for lock in glob.glob(str(out / "*.lock")) + glob.glob(str(out / "*" / "run.lock")):
        with open(lock) as f:
            try:
                fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                left.append(f"held lock {lock}")
    # A segment is named after its coupler's process: one whose coupler is gone is left behind.
    left += [f"segment {s}" for s in os.listdir("/dev/shm")
             if s.startswith("cfddem-") and s.rsplit("-", 1)[-1].isdigit() and not os.path.exists(f"/proc/{s.rsplit('-', 1)[-1]}")]
    return left


def pair(text):
    low, high = (float(v) for v in text.split(","))
    return low, high


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("programme", type=pathlib.Path)
    p.add_argument("--out", type=pathlib.Path, required=True)
    p.add_argument("--faults", type=int, default=50)
    p.add_argument("--seed", type=int, default=None, help="default: from the clock (printed)")
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--gap", type=pair, default=(3.0, 8.0), help="seconds between faults, at random between")
    p.add_argument("--pause", type=pair, default=(0.5, 2.0), help="seconds a SIGSTOP lasts, at random between")
    p.add_argument("--tolerances", type=pathlib.Path, default=ROOT / "tests/reference/campaign.json")
    p.add_argument("--headline", default="final_erosion_ratio,peak_friction_angle_100kPa", type=lambda t: t.split(","),
                   help="campaign.csv columns held to the tolerances after a take-up")
    p.add_argument("--cfddem", type=pathlib.Path, default=ROOT / "build/bin/cfddem")
    args = p.parse_args(argv)
    seed = args.seed if args.seed is not None else int(time.time())
    rng = random.Random(seed)
    started = time.monotonic()

    def log(text):
        print(f"[{time.monotonic() - started:7.1f} s] {text}", flush=True)

    log(f"seed {seed}: {args.faults} faults, one every {args.gap[0]:g}-{args.gap[1]:g} s")
    undisturbed = subprocess.run(campaign_command(args.cfddem, args.programme, args.out / "undisturbed", args.jobs),
                                 capture_output=True, text=True)
    if undisturbed.returncode != 0:
        log(f"the undisturbed campaign failed: {undisturbed.stderr[-800:]}")
        return 1
    names = _names(args.out / "undisturbed")
    log(f"undisturbed: {', '.join(names)} completed")
    tolerances = json.load(open(args.tolerances))["tolerance"]
    faults, starts, report, left, ok, resumes = [], 0, {}, [], True, 0
    while len(faults) < args.faults:
        folder = args.out / ("disturbed" if not report else f"disturbed_{len(report) + 1}")
        sent_before = len(faults)
        starts += disturb(args, folder, set(names), rng, log, faults)
        if len(faults) == sent_before:
            log(f"{folder.name}: the campaign completed before a fault landed: a shorter --gap sends them")
            return 1
        report[folder.name], round_ok = compare(args, folder, names, tolerances)
        ok &= round_ok
        left += leftovers(folder, names)
        resumes += sum(len(take_ups(folder / n)) for n in names)
    summary = {"seed": seed, "faults": len(faults), "by_signal": _count(faults, "signal"),
               "by_process": _count(faults, "process"), "campaign_starts": starts, "resumes": resumes,
               "rounds": report, "left_behind": left, "ok": ok and not left, "faults_sent": faults}
    with open(args.out / "chaos.json", "w") as f:
        json.dump(summary, f, indent=2)
    log(f"{len(faults)} faults ({summary['by_signal']}; {summary['by_process']}), {starts} campaign starts, "
        f"{resumes} resumes")
    for name, r in ((f"{k} {n}", r) for k, specimens in report.items() for n, r in specimens.items()):
        heads = "; ".join(f"{c} {h['disturbed']:.6g} against {h['undisturbed']:.6g} ({100 * h['difference']:.2g} %, "
                          f"tolerance {100 * h['tolerance']:.2g} %)" for c, h in r["headline"].items())
        log(f"{name}: {'ok' if r['ok'] else 'NOT OK'}: taken up {len(r['take_ups'])} times; equal to the bit: "
            f"{', '.join(r['stages_equal_to_the_bit']) or 'none'}; after a take-up: "
            f"{', '.join(r['stages_after_a_take_up']) or 'none'}{'; ' + heads if heads else ''}"
            f"{'; unequal: ' + ', '.join(r['unequal_values']) if r['unequal_values'] else ''}")
    log(f"left behind: {', '.join(left) or 'nothing'}")
    return 0 if summary["ok"] else 1


def _names(out):
    with open(out / "campaign.csv") as f:
        return [r["specimen"] for r in csv.DictReader(f)]


def _count(faults, key):
    counts = {}
    for fault in faults:
        counts[fault[key]] = counts.get(fault[key], 0) + 1
    return counts


if __name__ == "__main__":
    sys.exit(main())
