"""The results package (python/cfddem, `import cfddem`) on the programme test's runs: it is
importable by Debian's Python from anywhere (setup.sh installs it); on the "strong" run
(seepage, then two branches) its stages come in the order they ran with each branch's
confining pressure as the number the case planned; every column has a unit; the rows it
reads end in the values summary.json recorded; the fluid's profile flows up through
every layer, on the mean as much as the seepage's own flow over the fluid's section; a snapshot's
contacts join grains it holds, its fluid cells average to the stage-end profile, and its
grains are those the rows count; the folder of the programme's runs opens as a campaign
with a row per run."""
import math
import os
import subprocess

import numpy as np

import harness

args = harness.arguments()
os.makedirs(args.work, exist_ok=True)
checks = harness.Checks()
programme = os.path.join(os.path.dirname(args.work), "programme")
strong = os.path.join(programme, "strong")
checks.true("the programme's strong run has completed",
            os.path.exists(os.path.join(strong, "summary.json")) and harness.summary(strong)["status"] == "completed")
if checks.failed:
    checks.finish()

# Importable without any path set, from a folder that is not the project's.
found = subprocess.run(["/usr/bin/python3", "-c", "import cfddem, sys; print(cfddem.__file__)"], cwd="/",
                       capture_output=True, text=True, env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})
checks.true("`import cfddem` works from / without PYTHONPATH", found.returncode == 0,
            found.stdout.strip() or found.stderr[-300:])

import cfddem  # noqa: E402  (after the check that it can be imported)

run = cfddem.open(strong)
checks.true("a run folder opens as a Run", isinstance(run, cfddem.Run), repr(run))
summary = harness.summary(strong)
checks.true("its stages in the order they ran", run.labels == list(summary["stages"]), f"({run.labels})")
planned = run.case["confining_pressures"]
branches = run.branches()
checks.true("its branches are the case's confining pressures, as numbers", list(branches) == planned,
            f"({list(branches)} vs {planned})")
checks.true("each branch holds the per-pressure stages, in the same order",
            len({tuple(s.name for s in stages) for stages in branches.values()}) == 1
            and all(len(stages) >= 2 for stages in branches.values()),
            f"({ {p: [s.label for s in v] for p, v in branches.items()} })")
shared = [s for s in run.labels if not run.stage(s).branch]
checks.true("the shared stages come first and have no pressure",
            run.labels[:len(shared)] == shared and run.stages.loc[shared, "confining_pressure"].isna().all())

for label in run.labels:
    stage = run.stage(label)
    series = stage.series
    unitless = [c for c in series.columns if not cfddem.unit_of(c)]
    checks.true(f"{label}: every one of its {len(series.columns)} columns has a unit", not unitless, f"({unitless[:5]})")
    times = series.index.to_numpy()
    checks.true(f"{label}: time is the index and increases", series.index.name == "time" and np.all(np.diff(times) > 0))
    final = stage.summary["final"]
    differ = [k for k, v in final.items() if k != "time" and k in series
              and not math.isclose(series[k].iloc[-1], v, rel_tol=1e-12, abs_tol=1e-300)]
    checks.true(f"{label}: its last row is the summary's", abs(times[-1] - final["time"]) < 1e-12 and not differ,
                f"({differ[:3]})")

seepage = run.stages_with("seepage")
checks.true("one stage ran with a seepage section", len(seepage) == 1)
seepage = seepage[0]
profile = seepage.profiles
cells = run.case["fluid"]["cells"]
checks.true("the seepage's profile is over the fluid's layers, z in metres",
            profile.sizes["z"] == cells[2] and profile.z.attrs["units"] == "m"
            and np.all(np.diff(profile.z.to_numpy()) > 0))
flux = profile["superficial_velocity"].to_numpy()
checks.true("the flow runs up through every layer, as the case's seepage says", np.all(flux > 0), f"({flux})")
# Over the fluid's whole section: the seepage's own superficial velocity is over the walls'
# section, which the confining servo moved in from the fluid's sides.
domain = run.case["fluid"]["domain"]
section = (domain["max"][0] - domain["min"][0]) * (domain["max"][1] - domain["min"][1])
checks.near("the profile's mean flow is the seepage's own flow (from the inflow, over the fluid's section)",
            abs(flux.mean()), abs(seepage.summary["final"]["seepage.flow_rate"]) / section, 0.02)

snapshot = seepage.snapshots[-1]
particles, contacts = snapshot.particles, snapshot.contacts
row = seepage.series.iloc[(np.abs(seepage.series.index - snapshot.time)).argmin()]
groups = particles["group"].value_counts()
checks.true("the last snapshot's grains per group are those its row counts",
            all(groups[g["name"]] == row[f"dem.count.{g['name']}"] for g in run.case["dem"]["particles"]),
            f"({dict(groups)})")
checks.true("its contacts join grains it holds",
            len(contacts) > 0 and contacts["a"].isin(particles.index).all() and contacts["b"].isin(particles.index).all())
gap = np.linalg.norm(particles.loc[contacts["a"], ["x", "y", "z"]].to_numpy()
                     - particles.loc[contacts["b"], ["x", "y", "z"]].to_numpy(), axis=1)
reach = particles.loc[contacts["a"], "radius"].to_numpy() + particles.loc[contacts["b"], "radius"].to_numpy()
checks.true("each contact's grains touch (centres no farther apart than their radii)", np.all(gap <= reach * 1.001),
            f"(largest gap / radii {np.max(gap / reach):.4f})")
fluid = snapshot.fluid
checks.true("its fluid cells are the case's grid, porosity within (0, 1]",
            dict(fluid.porosity.sizes) == {"z": cells[2], "y": cells[1], "x": cells[0]}
            and float(fluid.porosity.min()) > 0 and float(fluid.porosity.max()) <= 1)
if abs(snapshot.time - seepage.summary["final"]["time"]) < 1e-9:
    layers = fluid.porosity.mean(["x", "y"]).to_numpy()
    checks.true("the stage-end snapshot's porosity, averaged over each layer, is the stage-end profile",
                np.allclose(layers, profile["porosity"].to_numpy(), rtol=1e-9), f"({layers} vs {profile['porosity'].values})")

tri = run.triaxial
checks.true("the triaxial figures of each branch's shear, with its pressure",
            sorted(tri["confining_pressure"]) == sorted(planned) and tri["peak_friction_angle"].between(5, 60).all(),
            f"({tri[['confining_pressure', 'peak_friction_angle']].to_dict('records')})")

campaign = cfddem.open(programme)
checks.true("the folder of the programme's runs opens as a Campaign", isinstance(campaign, cfddem.Campaign),
            repr(campaign))
table = campaign.specimens
checks.true("its table has a row per run, each completed",
            set(table.index) == set(campaign.runs) and "strong" in table.index and (table["status"] == "completed").all(),
            f"({table['status'].to_dict()})")
column = "peak_friction_angle." + tri.index[0]
checks.true("and the strong run's friction angles in it", math.isclose(table.loc["strong", column],
                                                                       tri["peak_friction_angle"].iloc[0]))
# The worked example of an application in docs/architecture.md, as written there, loaded
# as the engine's tools load one: its observer and its campaign analysis are called.
import re  # noqa: E402
import cfddem.applications as applications  # noqa: E402
with open(os.path.join(args.root, "docs", "architecture.md")) as f:
    example = re.search(r"```python\n(.*?)```", f.read().split("## An application beside suffusion/")[1], re.S).group(1)
with open(os.path.join(args.work, "cfddem_app_fluidised_bed.py"), "w") as f:
    f.write(example)
applications.load(args.work)
seen = applications.observe(run)
height = run.stage(run.labels[-1]).column("particles.mean_z").iloc[-1]
checks.true("the architecture page's example application is loaded and observes a run",
            seen.scalars.get("bed_height") == (height, "relative"), f"({seen.scalars})")
columns = applications.analyse_campaign(programme)
checks.true("and its campaign analysis gives every completed run its column",
            set(columns) == {n for n, r in campaign.runs.items() if r.status == "completed"}
            and columns["strong"]["bed_height"] == height, f"({sorted(columns)})")
try:
    cfddem.open(args.work)
    checks.true("a folder that holds no run is refused", False)
except cfddem.RunError as e:
    checks.true("a folder that holds no run is refused, saying why", "neither a run folder" in str(e), f"({e})")
checks.finish()
