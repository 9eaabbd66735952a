"""The paper's programme on the quick specimen (cases/quick/specimen.yaml), reduced to
one or two confining pressures, from the prepared_specimen fixture's checkpoint at the
end of preparation (`cfddem run --from`), three runs two at a time:
  gentle: seepage upwards at i = 0.8 (below the critical gradient), sheared at 100 kPa
  strong: seepage upwards at i = 3.2, branched to 100 and 200 kPa from its seepage checkpoint
  intact_b: the specimen before erosion (seepage skipped), as the fixture's own run
            (intact_a) that generated, prepared and confined it
each held at 100 kPa all round through the seepage, as the case.
Known answers: the screen holds every coarse grain; every fine is in the simulation or
counted eroded, and the fines counted eroded left the specimen; the specimen sees the
case's hydraulic gradient within 1 % (the drop across it, between the clear fluid beyond
its ends); below Terzaghi's critical gradient (G_s - 1)(1 - n) the fines stay, above it
they leave; the wall box's void ratio rises as they leave; the flow follows Ergun's law
(viscous and inertial terms) for the specimen's void ratio and grains once the bed is at
rest; the servo holds 100 kPa through the seepage; the two branches start from one state; the dense specimen's q peaks and
softens before the end of shear; a run from the prepared specimen's checkpoint gives
the same friction angle as the run that prepared it, its first row is the state the
preparation ended in and its DEM takes up at the checkpoint's step; --from refuses a stage its run did
not complete and another specimen, touching nothing."""
from concurrent.futures import ThreadPoolExecutor
import os

import numpy as np
import harness

args = harness.arguments()
case = harness.QUICK_CASE
shear = ["stages[shear].duration=0.3"] + harness.QUICK_SOFT_ARGS  # 12 % axial strain
# 0.15 s of seepage: in this small specimen the fines that can pass the coarse grains'
# constrictions are all gone by about 0.3 s at either gradient; before that the stronger
# flow has taken more of them.
seepage = ["stages[seepage].duration=0.15"]
runs = {
    "gentle": ["stages[seepage].seepage.hydraulic_gradient=0.8", "confining_pressures=[100000]"] + seepage + shear,
    "strong": ["stages[seepage].seepage.hydraulic_gradient=3.2", "confining_pressures=[100000, 200000]"] + seepage + shear,
    "intact_b": harness.QUICK_INTACT,
}
fixture = (harness.prepared_specimen(args), "confine")
folders = {name: os.path.join(args.work, name) for name in runs}
with ThreadPoolExecutor(max_workers=2) as pool:
    results = dict(zip(runs, pool.map(
        lambda n: harness.run(args, case, folders[n], *runs[n], timeout=600, start=fixture), runs)))
folders["intact_a"] = fixture[0]

checks = harness.Checks()
for name, (rc, err, _) in results.items():
    checks.true(f"{name}: run completed", rc == 0, err[-1500:] if rc else "")
if checks.failed:
    checks.finish()

grain_mass = 2720 * np.pi / 6 * 0.002 ** 3
gradients = {"gentle": 0.8, "strong": 3.2}
erosion, over_ergun, void_ratios = {}, {}, {}

for name in ("gentle", "strong"):
    prepared = harness.series(folders[name], "confine")
    s = harness.series(folders[name], "seepage")
    coarse = prepared["dem.count.coarse"][-1]
    checks.true(f"{name}: no coarse grain crosses the screen",
                s["dem.removed.coarse.count"][-1] == 0 and s["dem.count.coarse"][-1] == coarse, f"({coarse:.0f} coarse)")
    initial = prepared["dem.count.fine"][-1]
    eroded_count = s["erosion.eroded_count"][-1]
    checks.true(f"{name}: every fine is in the simulation or counted eroded",
                s["dem.count.fine"][-1] + eroded_count == initial,
                f"({s['dem.count.fine'][-1]:.0f} + {eroded_count:.0f} of {initial:.0f})")
    eroded, left = s["erosion.eroded_mass"][-1], s["erosion.fines_in_specimen_mass"][-1]
    # The fines between the screen and the removal plane 2 mm above it are in transit:
    # lifted against their weight, they take a while to clear it.
    lost = initial * grain_mass - left
    checks.true(f"{name}: the fines counted eroded left the specimen", eroded <= lost + 1e-12,
                f"({eroded * 1e3:.3f} vs {lost * 1e3:.3f} g)")
    checks.near(f"{name}: eroded mass = eroded count x grain mass", eroded, eroded_count * grain_mass, 1e-9)
    checks.true(f"{name}: erosion only grows", np.all(np.diff(s["erosion.eroded_count"]) >= 0))
    half = slice(len(s["time"]) // 2, None)
    worst = max(np.abs(s[f"servo.{w}.stress"][half] / 1e5 - 1).max() for w in ("x_min", "x_max", "y_min", "y_max", "z_min"))
    checks.true(f"{name}: the servo holds every wall but the screen within 2 % of 100 kPa (second half)", worst < 0.02,
                f"(worst {worst:.2%})")
    # What the seepage left at its screen, the closing screen removes as the next stage
    # begins: the eroded mass then is the seepage's own plus that, to one fine.
    consolidated = harness.series(folders[name], "consolidate_100kPa")
    closed = consolidated["dem.removed.fine.mass"][0] / (initial * grain_mass)
    left_at_screen = s["erosion.ratio"][-1] + s["erosion.at_screen_ratio"][-1]
    checks.near(f"{name}: the fines at the screen as the seepage ends are the ones its closing removes",
                closed, left_at_screen, 1.01 / initial / max(left_at_screen, 1e-9))
    erosion[name] = s["erosion.ratio"][-1]
    void_ratios[name] = (prepared["specimen.void_ratio"][-1], s["specimen.void_ratio"][-1])
    # The specimen sees the case's gradient: the drop between the clear fluid beyond its
    # two ends (the cells next to the inlet and the outlet faces) over its length. The
    # median over the stage's second half: the outlet cell's pressure jumps by multiples of
    # about 110 Pa from row to row as the fines in transit are removed inside it.
    length = s["dem.wall_position.z_max"] - s["dem.wall_position.z_min"]
    gradient = (s["fluid.pressure.z_min"] - s["fluid.pressure.z_max"]) / (1000 * 9.81 * length)  # flowing up
    realised = np.median(gradient[len(gradient) // 2:])
    checks.near(f"{name}: the hydraulic gradient across the specimen is the case's (median of the stage's second half)",
                realised, gradients[name], 0.01)
    over_ergun[name] = s["seepage.permeability_over_ergun"]
# Below the critical gradient the flow cannot lift the fines out: the gentle bed is at
# rest after the fines that fell as gravity came on have settled (by about 0.08 s), and
# its k is then steady, 1.66-1.70 times Ergun's (Re about 500, Ergun's inertial term
# 0.9 of its gradient; above 1 by Di Felice's law and the loose packing against the walls
# of a specimen three grains wide). At 3.2 the fines moving through the pores add their
# drag (k / Ergun's falls from 1.9 to 1.4 as they leave), so the two are not compared.
steady = over_ergun["gentle"][-len(over_ergun["gentle"]) // 3:]
checks.true("gentle: measured k / Ergun's k steady over the last third, within 5 %",
            steady.max() / steady.min() - 1 < 0.05, f"({steady.min():.3f}-{steady.max():.3f})")
checks.true("measured k / Ergun's k between 1 and 2 at both gradients (Di Felice's law, walls)",
            all(1 < r[-1] < 2 for r in over_ergun.values()), f"({[round(r[-1], 3) for r in over_ergun.values()]})")
# Terzaghi's critical gradient (G_s - 1)(1 - n) of the wall box: about 0.98 here. Below
# it the fines' weight beats the drag and few leave (7 of 936, those next to the screen);
# above it they are lifted out (168 by 0.15 s).
n = void_ratios["gentle"][0] / (1 + void_ratios["gentle"][0])
critical = (2720 / 1000 - 1) * (1 - n)
checks.true(f"below the critical gradient {critical:.2f} (i = 0.8) under 2 % of the fines leave in 0.15 s, "
            "above it (3.2) more than 5 %", 0.8 < critical < 3.2 and erosion["gentle"] < 0.02 < 0.05 < erosion["strong"],
            f"({erosion['gentle']:.3f} and {erosion['strong']:.3f})")
before, after = void_ratios["strong"]
checks.true("strong: the wall box's void ratio rises as the fines leave", after > before, f"({before:.3f} -> {after:.3f})")

# Both branches of the strong specimen start from its seepage checkpoint.
c100, c200 = (harness.series(folders["strong"], f"consolidate_{p}kPa") for p in (100, 200))
checks.true("branches start from the same state",
            c100["time"][0] == c200["time"][0] and c100["specimen.void_ratio"][0] == c200["specimen.void_ratio"][0],
            f"(t {c100['time'][0]:.6g} / {c200['time'][0]:.6g} s)")
checks.true("each stage and branch left a checkpoint", all(
    os.path.isfile(os.path.join(folders["strong"], "checkpoints", f"{stage}.restart"))
    for stage in ["generate", "prepare", "confine", "seepage", "consolidate_100kPa", "shear_100kPa", "consolidate_200kPa", "shear_200kPa"]))

for name in ("gentle", "intact_a"):
    c = harness.series(folders[name], "consolidate_100kPa")
    tail = slice(len(c["time"]) - max(1, len(c["time"]) // 10), None)
    worst = max(abs(c[f"servo.{w}.stress"][tail].mean() / 1e5 - 1) for w in ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"])
    checks.true(f"{name}: consolidation servo within 1 % (last tenth, worst wall)", worst < 0.01, f"({worst:.2%})")
    sh = harness.series(folders[name], "shear_100kPa")
    loaded = sh["triaxial.axial_strain"] > 0.005
    # A side wall of this specimen touches a dozen coarse grains, and after the peak one
    # of them slipping moves its stress by a percent or two within an interval; the mixed
    # specimen's peak collapses (q falls by a third within 3 % axial strain) faster than
    # the walls can follow for a few intervals. The servo holds the mean tightly, 95 % of
    # the moments within 3 % and every moment within 25 % (the worst moment was 4.7-16.7 %
    # over this specimen and three grown from contact moduli changed by 1e-8). (The
    # triaxial scene, with hundreds of grains per wall, holds every moment within 1 %.)
    lateral = [sh[f"servo.{w}.stress_error"][loaded] for w in ["x_min", "x_max", "y_min", "y_max"]]
    mean = max(abs(e.mean()) for e in lateral)
    worst = max(np.abs(e).max() for e in lateral)
    held = min(np.mean(np.abs(e) < 0.03) for e in lateral)
    checks.true(f"{name}: lateral walls' mean stress within 0.3 % of 100 kPa after 0.5 % strain", mean < 0.003,
                f"({mean:.3%})")
    checks.true(f"{name}: lateral walls within 3 % of 100 kPa at 95 % of the moments after 0.5 % strain",
                held >= 0.95, f"({held:.1%} of them, worst wall)")
    checks.true(f"{name}: lateral walls within 25 % of 100 kPa at every moment after 0.5 % strain", worst < 0.25,
                f"({worst:.2%})")
    t = harness.summary(folders[name])["stages"]["shear_100kPa"]["triaxial"]
    checks.true(f"{name}: q peaks before the end of shear and softens after it (dense specimen)",
                t["axial_strain_at_peak"] < 0.9 * t["final_axial_strain"] and
                t["residual_deviatoric_stress"] < 0.95 * t["peak_deviatoric_stress"],
                f"(peak {t['peak_deviatoric_stress'] / 1e3:.0f} kPa at {t['axial_strain_at_peak']:.1%}, "
                f"residual {t['residual_deviatoric_stress'] / 1e3:.0f} kPa)")

phi = [harness.summary(folders[n])["stages"]["shear_100kPa"]["triaxial"]["peak_friction_angle"] for n in ("intact_a", "intact_b")]
checks.near("from the prepared specimen's checkpoint, the peak friction angle of the run that prepared it",
            phi[1], phi[0], 1e-9)
# The first new row of a run from the prepared specimen's checkpoint is the state its
# preparation ended in (the rows before it are copies), and its DEM took up at that step.
prepared, first = harness.series(fixture[0], "confine"), harness.series(folders["gentle"], "seepage")
continued = [k for k in ("time", "specimen.void_ratio_measured", "dem.kinetic_energy", "dem.count.fine",
                         "dem.wall_position.z_max") if first[k][0] != prepared[k][-1]]
checks.true("a run from the prepared specimen's checkpoint: its first row is the state the preparation ended in",
            not continued and "started_from" in harness.summary(folders["gentle"]), f"(differ: {continued})")
done = harness.summary(fixture[0])["stages"]
checks.true("... and its DEM took up at the checkpoint's step", harness.dem_start_step(folders["gentle"]) ==
            done["generate"]["steps"] + done["prepare"]["steps"] + done["confine"]["steps"], f"(step {harness.dem_start_step(folders['gentle'])})")

# --from refuses, before the run folder is touched, a stage its run did not complete and
# another specimen.
kept = os.path.join(args.work, "refused")
os.makedirs(kept, exist_ok=True)
with open(os.path.join(kept, "earlier.txt"), "w") as f:
    f.write("an earlier result")
for label, stage, overrides, says in (
        ("a stage the run did not complete", "seepage", [], "did not complete stage seepage"),
        ("a stage not in the plan", "soak", [], "not a stage of the case's plan"),
        ("another specimen", "prepare", ["dem.particles[1].fines_content.mass_fraction=0.2"], "not the same specimen")):
    rc, err, _ = harness.run(args, case, kept, *overrides, start=(fixture[0], stage))
    checks.true(f"--from refuses {label}: exit 2, says so", rc == 2 and says in err, f"({rc}: {err.strip()[-300:]})")
rc, err, _ = harness.run(args, case, kept, start=(os.path.join(args.work, "no_such_run"), "prepare"))
checks.true("--from refuses a folder that is no run: exit 2, says so", rc == 2 and "not a run folder" in err,
            f"({rc}: {err.strip()[-300:]})")
checks.true("--from refused: the folder is untouched", os.listdir(kept) == ["earlier.txt"], f"({os.listdir(kept)})")

strong = harness.summary(folders["strong"])["stages"]
checks.reference("programme", {
    "erosion_ratio_strong": erosion["strong"],
    "peak_friction_angle_intact_100kPa": phi[0],
    "peak_friction_angle_strong_200kPa": strong["shear_200kPa"]["triaxial"]["peak_friction_angle"],
    "void_ratio_after_seepage_strong": strong["seepage"]["final"]["specimen.void_ratio_measured"],
    "permeability_over_ergun_strong": over_ergun["strong"][-1],
})
checks.finish()
