"""The generation the project had before issue 24, made on purpose: the quick specimen's
grains dropped under gravity, without friction, through a box three times the
specimen's height, then straight into a short seepage. Known answers: the fines fall
through the coarse skeleton's constrictions (size ratio 6), so the layer figure that
passes the grown specimen (prepared_specimen.py, deviation 0.14) flags this one far past
its bound of 0.25, and the seepage says before it runs, in the log and in its summary,
that it starts from a segregated specimen."""
import os
import shutil

import yaml

import harness

args = harness.arguments()
shutil.rmtree(args.work, ignore_errors=True)
os.makedirs(args.work)
checks = harness.Checks()
# The old generation: dropped under gravity through a box three times the specimen's
# height (0.15 s: a fine grain falls 11 cm), then straight into a short seepage.
with open(os.path.join(args.root, harness.QUICK_CASE)) as f:
    case = yaml.safe_load(f)
tall = [0.036, 0.036, 0.14]
case["dem"]["domain"]["max"] = tall
for group in case["dem"]["particles"]:
    group["region"]["max"] = tall
stage = {s["name"]: s for s in case["stages"]}
stage["prepare"]["skip"] = True
stage["seepage"]["duration"] = 0.002
case["stages"] = [{"name": "generate", "duration": 0.15, "fluid": False, "friction": 0}, stage["prepare"], stage["seepage"]]
del case["confining_pressures"]
dropped_case = os.path.join(args.work, "dropped.yaml")
with open(dropped_case, "w") as f:
    yaml.safe_dump(case, f)
dropped = os.path.join(args.work, "dropped")
rc, err, _ = harness.run(args, dropped_case, dropped, timeout=300)
checks.true("the dropped specimen ran", rc == 0, err[-1500:] if rc else "")
if rc == 0:
    dropped_stages = harness.summary(dropped)["stages"]
    flagged = dropped_stages["generate"]["final"]["specimen.fines_deviation"]
    checks.true("the dropped specimen is flagged segregated by the same figure (deviation above 0.25)",
                flagged > 0.25, f"({flagged:.3f})")
    warnings = dropped_stages["seepage"].get("warnings", [])
    checks.true("its seepage begins with a warning that it is segregated",
                any("segregated" in w for w in warnings) and "segregated" in err, f"({warnings})")
checks.finish()
