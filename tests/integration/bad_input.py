"""Bad input: a clear error naming the file, the key and what was expected, exit code 2,
and nothing started or written as a result."""
import os
import shutil
import subprocess
import harness

args = harness.arguments()
checks = harness.Checks()
os.makedirs(args.work, exist_ok=True)
settling = os.path.join(args.root, "cases/validation/settling.yaml")
text = open(settling).read()


def attempt(label, case_path, overrides, must_say, cfddem=None):
    out = os.path.join(args.work, label)
    cmd = [cfddem or args.cfddem, "run", case_path, "--out", out]
    for o in overrides:
        cmd += ["--set", o]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    said = p.stderr
    checks.true(f"{label}: exit code 2", p.returncode == 2, f"(got {p.returncode}: {said.strip()[:300]})")
    for phrase in must_say:
        checks.true(f"{label}: says '{phrase}'", phrase in said, f"(said: {said.strip()[:300]})")
    checks.true(f"{label}: no results written", not os.path.exists(os.path.join(out, "summary.json"))
                and not os.path.exists(os.path.join(out, "results.h5")))


def write(name, content):
    path = os.path.join(args.work, name)
    with open(path, "w") as f:
        f.write(content)
    return path


attempt("unknown_key", write("unknown_key.yaml", text.replace("youngs_modulus:", "youngs_modulu:")), [],
        ["unknown_key.yaml", "dem.contact.youngs_modulu", "unknown key"])
attempt("wrong_type", settling, ["fluid.cells=abc"], [settling, "fluid.cells", "three positive whole numbers"])
attempt("negative_step", settling, ["dem.timestep=-1e-5"], [settling, "dem.timestep", "positive"])
attempt("not_finite", settling, ["fluid.viscosity=.nan"], ["fluid.viscosity", "positive"])
attempt("particle_too_large", settling, ["dem.particles[0].diameter=0.05"],
        ["dem.particles[0].diameter", "smaller than the DEM domain"])
attempt("outside_domain", settling, ["dem.particles[0].positions=[[0.5, 0.015, 0.1]]"],
        ["dem.particles[0].positions", "inside the DEM domain"])
attempt("unknown_drag_law", settling, ["fluid.drag=stokes_typo"], ["fluid.drag", "di_felice"])
attempt("no_pressure_face", settling, ["fluid.boundaries.z_max={type: wall}"], ["at least one face of type pressure"])
attempt("unknown_servo_wall", settling, ["stages[0].servo={target_stress: 1000, max_wall_speed: 0.01, walls: [roof]}"],
        ["stages[0].servo.walls", "x_min", "roof"])
attempt("unknown_servo", settling, ["stages[0].servo={controller: pid, target_stress: 1000, max_wall_speed: 0.01}"],
        ["stages[0].servo.controller", "adaptive"])
attempt("bad_override", settling, ["stages.7.duration=1"], ["stages.7.duration", "not an index"])
attempt("truncated_yaml", write("truncated.yaml", text[: len(text) // 2] + "\n  - [unclosed"), [],
        ["truncated.yaml", "not valid YAML"])
attempt("binary_garbage", write("garbage.yaml", "\x00\x01\x02\xff" * 40), [], ["garbage.yaml"])
# Impossible specimens and programmes, on the quick specimen.
quick = os.path.join(args.root, "cases/quick/specimen.yaml")
attempt("fines_fraction_above_one", quick, ["dem.particles[1].fines_content.mass_fraction=1.2"],
        ["dem.particles[1].fines_content.mass_fraction", "(0, 1)"])
attempt("fines_fraction_negative", quick, ["dem.particles[1].fines_content.mass_fraction=-0.1"],
        ["dem.particles[1].fines_content.mass_fraction", "(0, 1)"])
attempt("coarse_larger_than_box", quick, ["dem.particles[0].diameter=0.04"],
        ["dem.particles[0].diameter", "smaller than the DEM domain"])
attempt("void_ratio_unreachable", quick, ["dem.particles[0].fills.void_ratio=0.3"],
        ["dem.particles[0].fills.void_ratio", "random close packing"])
attempt("zero_confining_pressure", quick, ["confining_pressures=[100000, 0]"],
        ["confining_pressures", "positive"])
attempt("shear_before_consolidation", quick, ["stages[consolidate].skip=true", "stages[1].servo.walls=[z_max]"],
        ["stage 'shear'", "consolidates the specimen"])
attempt("seepage_after_shear", quick, ["stages=[{name: generate, duration: 0.1, fluid: false}, "
        "{name: consolidate, duration: 0.1, fluid: false, servo: {target_stress: 1000, max_wall_speed: 0.1}}, "
        "{name: shear, duration: 0.1, fluid: false, servo: {target_stress: 1000, max_wall_speed: 0.1, "
        "walls: [x_min, x_max]}, loading: {axis: z, strain_rate: 0.1}}, {name: erode, duration: 0.1, screen: true, "
        "seepage: {hydraulic_gradient: 1, flow_direction: up}}]", "confining_pressures=[]"],
        ["stage 'erode'", "seepage before shearing"])
attempt("pressures_without_branch", quick, ["stages[consolidate].servo.target_stress=1000", "stages[shear].servo.target_stress=1000"],
        ["confining_pressures", "target_stress: confining"])
attempt("confining_without_pressures", settling, ["stages[0].servo={target_stress: confining, max_wall_speed: 0.01}"],
        ["stages[0].servo.target_stress", "confining_pressures"])
attempt("screen_not_at_outlet", quick, ["stages[seepage].seepage.flow_direction=down"],
        ["stages[3].screen", "seepage outlet z_min"])
attempt("missing_file", os.path.join(args.work, "no_such_case.yaml"), [], ["no_such_case.yaml", "no such case file"])

# A coupler whose children are not beside it: the missing executable is named.
lonely = os.path.join(args.work, "lonely")
os.makedirs(lonely, exist_ok=True)
shutil.copy(args.cfddem, os.path.join(lonely, "cfddem"))
attempt("missing_executable", settling, [], ["dem_proc", "was not found"], cfddem=os.path.join(lonely, "cfddem"))

p = subprocess.run([args.cfddem, "check", settling, "--set", "dem.timestep=5e-4"], capture_output=True, text=True)
checks.true("check flags a DEM step past the Rayleigh limit", p.returncode == 1 and "NOT OK" in p.stderr
            and "Rayleigh" in p.stderr, f"(exit {p.returncode})")
checks.finish()
