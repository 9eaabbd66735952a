#!/usr/bin/python3
"""`cfddem campaign PROGRAMME [--jobs N] [--out DIR]`: every specimen of a test programme,
a few at a time, then the paper's figures and one table over all of them.

    cfddem campaign cases/paper/ --jobs 4          # the folder's programme.yaml
    cfddem campaign cases/quick/programme.yaml --out runs/quick --jobs 2
    cfddem campaign cases/paper/ --slurm [--slurm-option=--partition=long ...]

The programme names the case (relative to itself) and lists the specimens, each the case
with its own overrides:

    case: specimen.yaml
    specimens:
      - name: FC10_i3.2
        set: {"stages[seepage].seepage.hydraulic_gradient": 3.2}
    from: {run: ../runs/FC10_prepared, stage: prepare}   # optional

With `from`, every specimen starts from that run's checkpoint at the end of that stage
(`cfddem run --from`): one prepared specimen for all, the overrides acting on the stages
after it.

Each specimen runs into DIR/NAME (default DIR: runs/<programme's folder or name>).
Specimens that completed before are kept; interrupted or failed ones are taken up again
with `cfddem resume` from their newest checkpoint (delete a specimen's folder to run it
afresh, e.g. after changing its settings). SIGINT or SIGTERM stops every run under way
after its current interval, each with a checkpoint: the same command goes on from there.
When every specimen has run, each application's analysis (cfddem.applications; the
suffusion programme's is `cfddem analyse`: erosion ratio against time and against
hydraulic gradient per fines content, contacts, void ratios, shear curves, peak friction
angle against void ratio, table3.md) writes its figures into DIR, and campaign.csv gets a
row per specimen with its status, wall time and the columns the analyses gave it (the
suffusion programme's: erosion ratio, permeability, void ratios and friction angles),
then DIR/report/index.html links every specimen's report. Exit 0 when every specimen
completed, 1 otherwise, 2 on bad input.

--slurm writes DIR/campaign.slurm (a job array, one task per specimen, each task this
command with --task K, which runs that specimen alone) and DIR/analysis.slurm (the
figures and table once the array is done) instead of running anything, and prints how
to submit them."""
import argparse
import csv
import math
import pathlib
import shlex
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import yaml

import cfddem
import cfddem.applications as applications
import cfddem_report as report
import cfddem_runs as runs

applications.load()


def fail(message):
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def yaml_value(value):
    """A --set value as the case reader parses it (YAML flow style)."""
    return yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("\n...").strip()


def read_programme(path):
    """The case and the specimens of a programme file (or of a folder's programme.yaml)."""
    if path.is_dir():
        path = path / "programme.yaml"
    try:
        text = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        fail(f"{path}: {e}")
    if not isinstance(text, dict) or "case" not in text or not isinstance(text.get("specimens"), list) \
            or not text["specimens"]:
        fail(f"{path}: expected 'case' (a case file) and a non-empty list 'specimens'")
    case = (path.parent / str(text["case"])).resolve()
    if not case.is_file():
        fail(f"{path}: case: no such file {case}")
    names = set()
    for i, s in enumerate(text["specimens"]):
        if not isinstance(s, dict) or not isinstance(s.get("name"), str) or not s["name"].replace("_", "").replace(
                "-", "").replace(".", "").isalnum():
            fail(f"{path}: specimens[{i}]: expected a mapping with a name (letters, digits, '_', '-', '.')")
        if s["name"] in names:
            fail(f"{path}: specimens[{i}]: the name {s['name']} is used twice")
        names.add(s["name"])
        if not isinstance(s.get("set", {}), dict):
            fail(f"{path}: specimens[{i}].set: expected a mapping of case keys to values")
    return path, case, text["specimens"], read_start(path, text.get("from"))


def read_start(path, start):
    """`from: {run: FOLDER, stage: LABEL}`: (the run folder, the stage), or None."""
    if start is None:
        return None
    if not isinstance(start, dict) or set(start) != {"run", "stage"}:
        fail(f"{path}: from: expected {{run: a run folder, stage: its stage to start after}}, got {start}")
    run = (path.parent / str(start["run"])).resolve()
    if not (run / "summary.json").is_file():
        fail(f"{path}: from.run: {run} is not a run folder (no summary.json)")
    return run, str(start["stage"])


def overrides(specimen):
    return [("name", specimen["name"])] + [(k, yaml_value(v)) for k, v in specimen.get("set", {}).items()]


def check_all(case, specimens):
    """Every specimen's case is read before any runs: a typo costs nothing."""
    for s in specimens:
        error = runs.input_error(case, overrides(s))
        if error:
            fail(f"specimen {s['name']}: {error}")


def table(out, specimens, statuses, columns):
    """campaign.csv: one row per specimen, its status and wall time, then the columns the
    applications' analyses gave it (cfddem.applications)."""
    rows = []
    for specimen, status in zip(specimens, statuses):
        folder = out / specimen["name"]
        row = {"specimen": specimen["name"], "status": status}
        if cfddem.is_run(folder):
            row["wall_time"] = cfddem.Run(folder).summary.get("wall_time")
        row.update(columns.get(specimen["name"], {}))
        rows.append({k: ("" if isinstance(v, float) and math.isnan(v) else v) for k, v in row.items()})
    names = list(dict.fromkeys(k for row in rows for k in row))
    with open(out / "campaign.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=names)
        writer.writeheader()
        writer.writerows(rows)


def slurm_scripts(programme, out, count, options):
    """The job array (one task per specimen) and the analysis after it."""
    here = [str(runs.CFDDEM), "campaign", str(programme.resolve()), "--out", str(out.resolve())]
    head = "#!/bin/bash\n# Written by `cfddem campaign --slurm`; submit as its output says.\n"
    extra = "".join(f"#SBATCH {o}\n" for o in options)
    array = (head + f"#SBATCH --job-name=cfddem-{out.name}\n#SBATCH --array=0-{count - 1}\n"
             "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=2\n"  # dem_proc and the fluid process
             # Five minutes before the time limit only this script (the campaign) gets SIGTERM:
             # its run checkpoints and stops before Slurm ends every process of the task.
             "#SBATCH --signal=B:TERM@300\n"
             f"#SBATCH --output={out.resolve()}/slurm-%A_%a.log\n{extra}"
             f"exec {shlex.join(here)} --task \"$SLURM_ARRAY_TASK_ID\"\n")
    after = (head + f"#SBATCH --job-name=cfddem-{out.name}-analysis\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
             f"#SBATCH --output={out.resolve()}/slurm-analysis-%j.log\n{extra}"
             f"exec {shlex.join(here)} --analyse-only\n")
    out.mkdir(parents=True, exist_ok=True)
    for name, text in (("campaign.slurm", array), ("analysis.slurm", after)):
        (out / name).write_text(text)
        (out / name).chmod(0o755)
    print(f"{count} specimens: submit with\n"
          f"  job=$(sbatch --parsable {out / 'campaign.slurm'}) && "
          f"sbatch --dependency=afterany:${{job%%;*}} {out / 'analysis.slurm'}")


def finish(out, specimens, statuses):
    columns = applications.analyse_campaign(out)
    table(out, specimens, statuses, columns)
    if report.wanted() and cfddem.is_campaign(out):
        print(f"campaign: report {report.campaign_report(cfddem.Campaign(out))}")
    done = statuses.count("completed")
    print(f"campaign: {done} of {len(specimens)} specimens completed; "
          + (f"figures, tables and campaign.csv in {out}" if columns else f"campaign.csv in {out}, nothing to plot"))
    return 0 if done == len(specimens) else 1


def main():
    parser = argparse.ArgumentParser(prog="cfddem campaign", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("programme", type=pathlib.Path, help="a programme file, or a folder with programme.yaml")
    parser.add_argument("--out", type=pathlib.Path)
    parser.add_argument("--jobs", type=int, default=1, help="specimens run at the same time (two cores each)")
    parser.add_argument("--slurm", action="store_true", help="write Slurm scripts instead of running")
    parser.add_argument("--slurm-option", action="append", default=[],
                        help="an #SBATCH line for both scripts, e.g. --slurm-option=--time=7-00:00:00")
    parser.add_argument("--task", type=int, help="run only specimen K (0-based; a Slurm array task)")
    parser.add_argument("--analyse-only", action="store_true", help="only the figures and tables of what has run")
    args = parser.parse_args()
    path, case, specimens, start = read_programme(args.programme)
    out = args.out or pathlib.Path("runs") / (path.parent.name if path.name == "programme.yaml" else path.stem)
    if args.jobs < 1:
        fail(f"--jobs {args.jobs}: expected at least 1")
    if args.task is not None and not 0 <= args.task < len(specimens):
        fail(f"--task {args.task}: the programme has specimens 0 to {len(specimens) - 1}")
    if args.slurm:
        check_all(case, specimens)
        slurm_scripts(path, out, len(specimens), args.slurm_option)
        return 0
    if args.analyse_only:
        return finish(out, specimens, [runs.status_of(out / s["name"]) or "not run" for s in specimens])
    chosen = [specimens[args.task]] if args.task is not None else specimens
    check_all(case, chosen)
    runs.stop_on_signals()
    started = time.monotonic()
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        statuses = list(pool.map(lambda s: runs.run_case(case, out / s["name"], overrides(s), s["name"], start=start),
                                 chosen))
    print(f"campaign: {len(chosen)} specimens in {time.monotonic() - started:.0f} s", flush=True)
    if runs.stopping.is_set():
        print("campaign: stopped; every run under way wrote a checkpoint: the same command goes on from there",
              file=sys.stderr)
        return 1
    if args.task is not None:
        return 0 if statuses == ["completed"] else 1
    return finish(out, specimens, statuses)


if __name__ == "__main__":
    sys.exit(main())
