"""The notebook example (examples/reading_results.ipynb) runs: its code cells, one after
another as a plain script (no Jupyter needed), on the programme test's strong run
compared with its gentle one; every figure it saves is written and is not blank."""
import json
import os
import subprocess

import matplotlib.image
import numpy as np

import harness

args = harness.arguments()
os.makedirs(args.work, exist_ok=True)
checks = harness.Checks()
notebook = os.path.join(args.root, "examples", "reading_results.ipynb")
with open(notebook) as f:
    cells = json.load(f)["cells"]
code = [("".join(c["source"])) for c in cells if c["cell_type"] == "code"]
checks.true("the notebook keeps no outputs (its figures come from running it)",
            all(not c.get("outputs") for c in cells if c["cell_type"] == "code"))
script = os.path.join(args.work, "reading_results.py")
with open(script, "w") as f:
    f.write("\n\n".join(code) + "\n")
programme = os.path.join(os.path.dirname(args.work), "programme")
env = {**os.environ, "MPLBACKEND": "Agg", "CFDDEM_EXAMPLE_RUN": os.path.join(programme, "strong"),
       "CFDDEM_EXAMPLE_OTHER": os.path.join(programme, "gentle"), "CFDDEM_EXAMPLE_FIGURES": args.work}
p = subprocess.run(["/usr/bin/python3", script], cwd=os.path.join(args.root, "examples"), env=env,
                   capture_output=True, text=True, timeout=240)
checks.true(f"its {len(code)} code cells run", p.returncode == 0, p.stderr[-1500:])
for name in ("erosion_curve", "q_strain", "two_runs"):
    path = os.path.join(args.work, f"{name}.png")
    pixels = matplotlib.image.imread(path) if os.path.isfile(path) else None
    checks.true(f"{name}.png is drawn and not blank", pixels is not None and np.ptp(pixels[..., :3]) > 0.3)
checks.finish()
