"""Snapshots and pictures, on the programme test's "strong" run (seepage, then two
branches): results.xmf, read as ParaView's XDMF reader reads it (every HDF5 dataset it
names exists with the shape it says), steps through the snapshots of every stage in one
increasing time; each stage's last snapshot agrees with the run's summary (particles per
group, contacts per class, strong and weak); contacts join touching grains; the fluid
cells are those the fluid solver reported; `cfddem render` draws non-blank pictures of
the expected size. Where ParaView's pvpython is installed, its reader opens the file too."""
import os
import shutil
import subprocess
import xml.etree.ElementTree as ET

import h5py
import matplotlib.image
import numpy as np

import harness

args = harness.arguments()
checks = harness.Checks()
run = os.path.join(os.path.dirname(args.work), "programme", "strong")
ok = os.path.exists(os.path.join(run, "summary.json")) and harness.summary(run)["status"] == "completed"
checks.true("the programme's strong run has completed", ok)
if not ok:
    checks.finish()
summary = harness.summary(run)
index = ET.parse(os.path.join(run, "results.xmf")).getroot()
h5 = h5py.File(os.path.join(run, "results.h5"), "r")

# Every dataset the index names, with its shape.
items = [d for d in index.iter("DataItem") if d.get("Format") == "HDF"]
bad = []
for d in items:
    name, path = d.text.strip().split(":", 1)
    shape = tuple(int(x) for x in d.get("Dimensions").split())
    if name != "results.h5" or path not in h5 or h5[path].shape != shape:
        bad.append(f"{d.text.strip()} {shape} -> {h5[path].shape if path in h5 else 'missing'}")
checks.true(f"all {len(items)} datasets the index names exist with its shapes", items and not bad, f"({bad[:3]})")

steps = index.find("Domain/Grid").findall("Grid")
times = [float(g.find("Time").get("Value")) for g in steps]
checks.true(f"one time series of {len(steps)} snapshots, strictly increasing in time",
            len(steps) > 5 and all(b > a for a, b in zip(times, times[1:])))
stages = {}
for g in steps:
    stage, number = g.get("Name").rsplit(" ", 1)
    stages.setdefault(stage, []).append((number, {c.get("Name") for c in g.findall("Grid")}))
checks.true("every stage of the run has snapshots", set(stages) == set(summary["stages"]),
            f"(index {sorted(stages)}, run {sorted(summary['stages'])})")
checks.true("the seepage stage has several, all with the fluid",
            len(stages.get("seepage", [])) >= 3 and all("fluid" in parts for _, parts in stages["seepage"]))
checks.true("stages without fluid have no fluid grid",
            all("fluid" not in parts for s, snaps in stages.items() if s != "seepage" for _, parts in snaps))

groups = ["coarse", "fine"]
classes = ["coarse-coarse", "coarse-fine", "fine-fine"]
for stage, snaps in stages.items():
    last = h5[f"stages/{stage}/snapshots/{snaps[-1][0]}"]
    final = summary["stages"][stage]["final"]
    p, c = last["particles"], last["contacts"]
    counts = [int((p["type"][:] == t).sum()) for t in (1, 2)]
    checks.true(f"{stage}: particles per group as the summary says",
                counts == [final[f"dem.count.{g}"] for g in groups], f"({counts})")
    checks.true(f"{stage}: contacts as the summary says", len(c["normal_force"]) == final["dem.contacts.count"],
                f"({len(c['normal_force'])} vs {final['dem.contacts.count']})")
    strong, klass = c["strong"][:].astype(bool), c["class"][:]
    by_class = [[int(((klass == k) & s).sum()) for s in (strong, ~strong)] for k in range(3)]
    expected = [[final[f"dem.contacts.{name}.{kind}"] for kind in ("strong", "weak")] for name in classes]
    checks.true(f"{stage}: strong and weak contacts per class as the summary says", by_class == expected,
                f"({by_class} vs {expected})")
    # The two ends of a contact are grains that overlap.
    pos, radius = p["position"][:], p["radius"][:]
    ends = c["connectivity"][:]
    if len(ends):
        gap = np.linalg.norm(pos[ends[:, 0]] - pos[ends[:, 1]], axis=1) - radius[ends[:, 0]] - radius[ends[:, 1]]
        checks.true(f"{stage}: every contact joins two overlapping grains", (gap <= 1e-9).all(),
                    f"(largest gap {gap.max():.3g} m)")

# The seepage's last fluid cells are the ones the solver reported at the stage's end.
snap = h5[f"stages/seepage/snapshots/{stages['seepage'][-1][0]}/fluid"]
profiles = harness.profiles(run, "seepage")
porosity = snap["porosity"][:]
checks.true("seepage: the cells' porosity, layer by layer, is the solver's profile",
            np.allclose(porosity.mean(axis=(1, 2)), profiles["z.porosity"], rtol=1e-9))
flux = (porosity * snap["velocity"][..., 2]).mean(axis=(1, 2))
checks.true("seepage: and so is the superficial velocity",
            np.allclose(flux, profiles["z.superficial_velocity"], rtol=1e-9, atol=1e-12))
checks.true("seepage: water flows up through the specimen, as the case's seepage", flux.mean() > 0, f"({flux.mean():.3g} m/s)")
h5.close()

# Pictures.
pictures = os.path.join(run, "pictures")
shutil.rmtree(pictures, ignore_errors=True)
p = subprocess.run([args.cfddem, "render", run], capture_output=True, text=True, timeout=300)
checks.true("cfddem render succeeds", p.returncode == 0, p.stderr[-800:])
for name in ("specimen_before_seepage", "specimen_after_seepage", "strong_contacts_after_seepage",
             "fluid_during_seepage"):
    path = os.path.join(pictures, f"{name}.png")
    if not os.path.exists(path):
        checks.true(f"{name}.png written", False)
        continue
    image = matplotlib.image.imread(path)[..., :3]
    colours = len(np.unique((image * 255).astype(np.uint8).reshape(-1, 3), axis=0))
    checks.true(f"{name}.png: 640 x 640 and not blank", image.shape[:2] == (640, 640) and colours > 50
                and image.std() > 0.05, f"({image.shape[1]} x {image.shape[0]}, {colours} colours)")
p = subprocess.run([args.cfddem, "render", args.work], capture_output=True, text=True, timeout=60)
checks.true("render of a folder that is not a run: exit 2 and says why",
            p.returncode == 2 and "no results.h5" in p.stderr, f"({p.returncode}: {p.stderr.strip()})")

# ParaView's own reader, where it is installed (not among the project's packages).
if shutil.which("pvpython"):
    script = ("import sys\nfrom paraview.simple import XDMFReader\n"
              "r = XDMFReader(FileNames=[sys.argv[1]])\nr.UpdatePipelineInformation()\n"
              "print(len(r.TimestepValues))\n")
    os.makedirs(args.work, exist_ok=True)
    script_path = os.path.join(args.work, "paraview_reads.py")
    with open(script_path, "w") as f:
        f.write(script)
    p = subprocess.run(["pvpython", script_path, os.path.join(run, "results.xmf")], capture_output=True,
                       text=True, timeout=300)
    said = p.stdout.strip().splitlines()
    checks.true("ParaView's XDMF reader sees every snapshot", p.returncode == 0 and said and said[-1] == str(len(steps)),
                f"({said[-1:] if said else p.stderr[-300:]})")
else:
    checks.skip("ParaView's own reader", "pvpython is not installed (Debian's paraview package, not among the project's)")
checks.finish()
