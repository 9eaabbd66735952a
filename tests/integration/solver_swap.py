"""Swap test: the native and the OpenFOAM fluid solver, run on the same scenes with the
same DEM side, agree within 2 % on the settling grain's terminal velocity, on the packed
bed's pressure drop at every velocity, on the pressure along the column (no odd-even
pattern at the bed's surfaces) and on the flow a pressure difference drives through the
bed. Reads the run folders of the packed_bed,
packed_bed_openfoam, settling_implicit and settling_implicit_openfoam tests (CTest runs
them first)."""
import os

import numpy as np

import harness

args = harness.arguments()
runs = os.path.dirname(args.work)
checks = harness.Checks()


def folder(test):
    path = os.path.join(runs, test)
    ok = os.path.exists(os.path.join(path, "results.h5")) and harness.summary(path)["status"] == "completed"
    checks.true(f"{test} has completed results", ok)
    if not ok:
        checks.finish()
    return path


native, openfoam = folder("packed_bed"), folder("packed_bed_openfoam")
# The DEM side does not depend on the fluid solver: the poured bed is the same grain for grain.
pour = [harness.series(f, "pour") for f in (native, openfoam)]
checks.true("same poured bed with either solver (mean height, kinetic energy)",
            pour[0]["particles.mean_z"][-1] == pour[1]["particles.mean_z"][-1]
            and pour[0]["dem.kinetic_energy"][-1] == pour[1]["dem.kinetic_energy"][-1])
for stage in ["flow_re2", "flow_re6", "flow_re20", "flow_re60", "flow_re200"]:
    drop, profile = [], []
    for f in (native, openfoam):
        s = harness.series(f, stage)
        drop.append(s["fluid.pressure.z_min"][-1] - s["fluid.pressure.z_max"][-1])
        profile.append(harness.profiles(f, stage)["z.pressure"])
    checks.near(f"{stage}: pressure drop, OpenFOAM against native [Pa]", drop[1], drop[0], 0.02)
    worst = np.abs(profile[1] - profile[0]).max() / drop[0]
    checks.true(f"{stage}: pressure along the column within 2 % of the drop", worst < 0.02, f"({worst:.2%})")
s = [harness.series(f, "pressure_driven") for f in (native, openfoam)]
checks.near("pressure_driven: flow, OpenFOAM against native [m3/s]", s[1]["fluid.inflow.z_min"][-1],
            s[0]["fluid.inflow.z_min"][-1], 0.02)

native, openfoam = folder("settling_implicit"), folder("settling_implicit_openfoam")
terminal = []
for f in (native, openfoam):
    s = harness.series(f, "settle")
    terminal.append(-s["particles.mean_velocity.z"][s["time"] > 0.25].mean())
checks.near("settling: terminal velocity, OpenFOAM against native [m/s]", terminal[1], terminal[0], 0.02)
checks.finish()
