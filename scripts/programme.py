#!/usr/bin/python3
"""Runs a test programme: one cfddem run per specimen, each the programme's case with
that specimen's overrides, a few at a time, then the analysis of all of them.

    scripts/programme.py cases/quick/programme.yaml [--out runs/quick] [--jobs 2]

The programme file names the case (relative to itself) and lists the specimens:

    case: specimen.yaml
    specimens:
      - name: FC10_i3.2
        set: {stages[2].seepage.hydraulic_gradient: 3.2}

Every specimen's run folder (OUT/NAME) holds its resolved case, results and plots; OUT
holds the programme's plots and table (scripts/analyse.py). Exits non-zero when a
specimen failed; the others are still run and analysed."""
import argparse
import pathlib
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent


def yaml_value(value):
    """A --set value as the case reader parses it (YAML flow style)."""
    return yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("\n...").strip()


def read_programme(path):
    text = yaml.safe_load(path.read_text())
    if not isinstance(text, dict) or "case" not in text or not text.get("specimens"):
        sys.exit(f"error: {path}: expected 'case' and a non-empty list 'specimens'")
    case = (path.parent / text["case"]).resolve()
    if not case.is_file():
        sys.exit(f"error: {path}: case: no such file {case}")
    names = set()
    for i, s in enumerate(text["specimens"]):
        if not isinstance(s, dict) or "name" not in s:
            sys.exit(f"error: {path}: specimens[{i}]: expected a mapping with a name")
        if s["name"] in names:
            sys.exit(f"error: {path}: specimens[{i}]: the name {s['name']} is used twice")
        names.add(s["name"])
        if not isinstance(s.get("set", {}), dict):
            sys.exit(f"error: {path}: specimens[{i}].set: expected a mapping of case keys to values")
    return case, text["specimens"]


def run_specimen(cfddem, case, specimen, out):
    folder = out / specimen["name"]
    command = [str(cfddem), "run", str(case), "--out", str(folder), "--set", f"name={specimen['name']}"]
    for key, value in specimen.get("set", {}).items():
        command += ["--set", f"{key}={yaml_value(value)}"]
    started = time.monotonic()
    out.mkdir(parents=True, exist_ok=True)
    with open(out / f"{specimen['name']}.log", "w") as log:
        status = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT).returncode
    print(f"{specimen['name']}: {'completed' if status == 0 else f'FAILED (exit {status}, see {folder}/logs)'} "
          f"in {time.monotonic() - started:.0f} s", flush=True)
    return status


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("programme", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, help="folder of the runs (default runs/<programme file name>)")
    parser.add_argument("--jobs", type=int, default=2, help="specimens run at the same time (one core each)")
    parser.add_argument("--cfddem", type=pathlib.Path, default=ROOT / "build" / "bin" / "cfddem")
    args = parser.parse_args()
    case, specimens = read_programme(args.programme)
    out = args.out or pathlib.Path("runs") / args.programme.stem
    started = time.monotonic()
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        statuses = list(pool.map(lambda s: run_specimen(args.cfddem, case, s, out), specimens))
    print(f"programme: {statuses.count(0)} of {len(specimens)} specimens in {time.monotonic() - started:.0f} s")
    analysis = subprocess.run([sys.executable, str(ROOT / "scripts" / "analyse.py"), str(out)]).returncode
    sys.exit(1 if any(statuses) or analysis else 0)


if __name__ == "__main__":
    main()
