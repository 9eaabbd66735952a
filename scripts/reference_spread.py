#!/usr/bin/env python3
"""Measures the spread of the reference values that integration tests compare with
(tests/reference/*.json) and sets each value's tolerance to three times it.

The tests are run through ctest once as they are and RUNS times with CFDDEM_PERTURB=k
(k = 1..RUNS): every run a test makes then has its contact modulus and fluid viscosity
changed by k 1e-8 (tests/integration/harness.py), as small a change as another machine's
floating-point order could make. A value the scene's chaos amplifies spreads; one that
the scene determines does not. The unperturbed run's values become the reference,
the relative spread (max - min) / |mean| over all runs its spread, and
max(3 x spread, 1e-5) its tolerance.

    python3 scripts/reference_spread.py packed_bed programme [--runs 3] [--build build] [--work DIR]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "integration"))
import harness  # noqa: E402

FACTOR, FLOOR = 3.0, 1e-5


def record(tests, build, k, folder):
    """Runs the tests with CFDDEM_PERTURB=k, unless an earlier call into the same --work
    folder ran them; returns {scene: measured values} and ctest's exit code."""
    done = os.path.join(folder, "ctest_exit_code")
    if os.path.exists(done):
        with open(done) as f:
            code = int(f.read())
    else:
        env = dict(os.environ, CFDDEM_PERTURB=str(k), CFDDEM_RECORD_MEASURED=folder)
        env.pop("CFDDEM_UPDATE_REFERENCE", None)
        p = subprocess.run(["ctest", "--test-dir", build, "-j2", "--output-on-failure", "-R", f"^({'|'.join(tests)})$"],
                           env=env, capture_output=True, text=True)
        code = p.returncode
        if code:
            print(f"perturbation {k}: some checks failed:\n{p.stdout[-3000:]}", flush=True)
        os.makedirs(folder, exist_ok=True)
        with open(done, "w") as f:
            f.write(str(code))
    measured = {}
    for name in sorted(n for n in os.listdir(folder) if n.endswith(".json")):
        with open(os.path.join(folder, name)) as f:
            measured[name[:-len(".json")]] = json.load(f)
    return measured, code


def spread_of(values):
    mean = sum(values) / len(values)
    return (max(values) - min(values)) / abs(mean) if mean else max(values) - min(values)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("tests", nargs="+", help="ctest names of the tests whose references to measure")
    p.add_argument("--runs", type=int, default=3, help="perturbed runs besides the one as it is")
    p.add_argument("--build", default="build", help="the build folder ctest runs in")
    p.add_argument("--work", help="where the runs' measurements go; the runs a call made there are not made again")
    args = p.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="cfddem-spread-")
    runs = [record(args.tests, args.build, 0, os.path.join(work, "0"))]
    if runs[0][1]:
        sys.exit("the tests fail as they are: fix them before measuring their spread")
    runs += [record(args.tests, args.build, k, os.path.join(work, str(k))) for k in range(1, args.runs + 1)]
    for scene, values in runs[0][0].items():
        ref = harness.read_reference(scene)
        samples = {key: [r[0][scene][key] for r in runs if key in r[0].get(scene, {})] for key in values}
        ref["values"] = values
        ref["spread"] = {key: spread_of(v) for key, v in samples.items()}
        ref["tolerance"] = {key: max(FACTOR * s, FLOOR) for key, s in ref["spread"].items()}
        ref["spread_of"] = (f"{len(runs)} runs: as it is and with the contact modulus and fluid viscosity changed by "
                            f"k {harness.PERTURBATION:g} (k = 1..{len(runs) - 1}); tolerance {FACTOR:g} x spread, "
                            f"at least {FLOOR:g} (scripts/reference_spread.py)")
        harness.write_reference(scene, ref)
        print(f"{scene}:")
        for key in sorted(values):
            print(f"  {key:48s} {values[key]:<14.7g} spread {ref['spread'][key]:8.1e} "
                  f"tolerance {ref['tolerance'][key]:8.1e} ({len(samples[key])} runs)")
    print(f"(the runs are in {work})")


if __name__ == "__main__":
    main()
