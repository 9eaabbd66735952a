"""The seepage set-ups the paper leaves open, on the prepared_specimen fixture's specimen
(at its soft modulus, 0.1 s of seepage each, six runs two at a time):
  up_gentle, up_strong: upward flow (`seepage.flow_direction: up`, the screen on the top,
      the outlet) at 0.5 and 2 times Terzaghi's critical gradient, after a stage that
      unloads the walls to 50 Pa so that no wall holds the specimen down;
  down_fixed, down_loaded: downward flow at i = 3.2 between fixed walls, and with the top
      wall held at 10 kPa by its servo during seepage (the load the specimen carries);
  down_confined: downward flow at i = 3.2 with every wall but the screen held at 50 kPa
      (an all-round stress, after a stage that loads them);
  down_two_ranks: down_fixed with dem_proc on two MPI ranks.
Known answers: below the critical gradient i_c = (G_s - 1)(1 - n) the bottom wall still
carries the specimen, about (1 - i / i_c) of its weight in water; above it the specimen
lifts off the bottom and rises to the screen, and the walls hold it there with the
seepage force less that weight (i / i_c - 1 of it); in every set-up the walls, the screen
among them, carry what the grains weigh less what the fluid pushes (the grains are at
rest); the servo holds the top wall at its stress while fines leave; on two ranks the
rows list as many contacts as on one while grains leave through the screen; the erosion of
the end slices and of the interior adds up to the screen's tally, and the skeleton's
narrowest throat is that of three touching coarse grains; confined all round, the servo
holds its walls, and with them moved in the grains carry the pressure drop over the
walls' section (the fluid sees the walls)."""
from concurrent.futures import ThreadPoolExecutor
import copy
import os
import shutil

import numpy as np
import yaml

import harness

SOFT = {"youngs_modulus": 2.0e8, "timestep": 4.0e-6}
SPECIFIC_GRAVITY = 2.72
WATER = 1000 * 9.81  # unit weight [N/m3]
GRADIENT_UP = {"up_gentle": 0.5, "up_strong": 2.0}

args = harness.arguments()
shutil.rmtree(args.work, ignore_errors=True)
os.makedirs(args.work)
with open(os.path.join(args.root, harness.QUICK_CASE)) as f:
    quick = yaml.safe_load(f)
generate, prepare = quick["stages"][:2]
prepare["dem"] = dict(SOFT)
quick["confining_pressures"] = []


def seepage(gradient, direction, **extra):
    return {"name": "seepage", "duration": 0.1, "screen": True, "dem": dict(SOFT),
            "seepage": {"hydraulic_gradient": gradient, "flow_direction": direction}, **extra}


def write_case(name, stages, screen_face="z_min"):
    case = copy.deepcopy(quick)
    case["dem"]["screen"]["face"] = screen_face
    # The removal plane these set-ups' balances were measured with (the cases now take
    # 2 mm): while a tenth of the fines rain through the screen, the walls' balance
    # moves by a few percent of the weight with where the falling fines are taken out.
    case["dem"]["screen"]["removal_distance"] = 0.006
    case["stages"] = [generate, prepare] + stages
    path = os.path.join(args.work, f"{name}.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(case, f)
    return path


# Without gravity, so that the fines stay where the preparation left them.
unload = {"name": "unload", "duration": 0.03, "fluid": False, "gravity": False, "dem": dict(SOFT),
          "servo": {"controller": "adaptive", "walls": ["x_min", "x_max", "y_min", "y_max", "z_max"],
                    "target_stress": 50, "max_wall_speed": 0.01}}
hold_top = {"controller": "adaptive", "walls": ["z_max"], "target_stress": 1e4, "max_wall_speed": 0.05}
cases = {name: write_case(name, [unload, seepage(i, "up")], "z_max") for name, i in GRADIENT_UP.items()}
cases["down_fixed"] = write_case("down_fixed", [seepage(3.2, "down")])
cases["down_loaded"] = write_case("down_loaded", [seepage(3.2, "down", servo=hold_top)])
# All round: every wall but the screen at 50 kPa, first without fluid or gravity, then
# through the seepage; the side walls move in, and the fluid sees them.
confine = {"controller": "adaptive", "walls": ["x_min", "x_max", "y_min", "y_max", "z_max"], "target_stress": 5e4,
           "max_wall_speed": 0.05}
load_round = {"name": "load", "duration": 0.05, "fluid": False, "gravity": False, "dem": dict(SOFT), "servo": confine}
cases["down_confined"] = write_case("down_confined", [load_round, seepage(3.2, "down", servo=confine)])
cases["down_two_ranks"] = cases["down_fixed"]

fixture = (harness.prepared_specimen(args), "prepare")


def ranks(name):
    return ["processes.dem.ranks=2"] if name.endswith("two_ranks") else []


folders = {name: os.path.join(args.work, name) for name in cases}
with ThreadPoolExecutor(max_workers=2) as pool:
    results = dict(zip(cases, pool.map(lambda n: harness.run(args, cases[n], folders[n], *ranks(n), start=fixture),
                                       cases)))
checks = harness.Checks()
for name, (rc, err, _) in results.items():
    checks.true(f"{name}: run completed", rc == 0, err[-1500:] if rc else "")
if checks.failed:
    checks.finish()

WALLS = ("x_min", "x_max", "y_min", "y_max", "z_min", "z_max")
rows = {name: harness.series(folder, "seepage") for name, folder in folders.items()}


def weight(s):
    """The grains' weight [N] in every row (all of them, those in transit too)."""
    return 9.81 * sum(s[k] for k in s if k.startswith("dem.mass."))


def tail(s):
    return slice(len(s["time"]) * 9 // 10, None)


for name, s in rows.items():
    # Walls' force from the grains = fluid force - weight, for grains at rest (z up).
    on_walls = sum(s[f"dem.wall_force.{w}.z"] for w in WALLS)
    w = weight(s)
    # Falling fines make single rows scatter by a tenth of the weight: the last tenth's mean.
    imbalance = abs((on_walls - (s["particles.fluid_force.z"] - w))[tail(s)].mean())
    checks.true(f"{name}: the walls (screen included) carry the weight less the fluid force, within 3 % of the weight",
                imbalance < 0.03 * w[-1], f"({imbalance:.3g} N against {w[-1]:.3g} N)")

for name, gradient in GRADIENT_UP.items():
    s = rows[name]
    porosity = s["specimen.void_ratio"][0] / (1 + s["specimen.void_ratio"][0])
    critical = (SPECIFIC_GRAVITY - 1) * (1 - porosity)
    buoyant = weight(s)[0] * (1 - 1 / SPECIFIC_GRAVITY)
    bottom = -s["dem.wall_force.z_min.z"]
    rise = s["particles.mean_z"][-1] - s["particles.mean_z"][0]
    at = f"i = {gradient} ({gradient / critical:.2f} i_c, i_c {critical:.3f})"
    if gradient < critical:
        carried = bottom[tail(s)].mean() / buoyant
        checks.true(f"{name}: below i_c the bottom wall still carries the specimen, about 1 - i/i_c "
                    f"({1 - gradient / critical:.2f}) of its weight in water, within 0.15, at {at}",
                    abs(carried - (1 - gradient / critical)) < 0.15, f"({carried:.3f})")
        checks.true(f"{name}: and the specimen stays down (mean height within 1 mm)", abs(rise) < 1e-3,
                    f"({rise * 1e3:+.2f} mm)")
    else:
        lifted = s["time"] - s["time"][0] > 0.03
        # What is left on it are fines that fell out of the lifted skeleton.
        checks.true(f"{name}: above i_c the specimen lifts off the bottom wall (below 3 % of its weight in water "
                    f"after 0.03 s) at {at}", np.abs(bottom[lifted]).max() < 0.03 * buoyant,
                    f"({np.abs(bottom[lifted]).max():.3g} N of {buoyant:.3g} N)")
        checks.true(f"{name}: and rises to the screen (mean height up by more than 3 mm)", rise > 3e-3,
                    f"({rise * 1e3:+.2f} mm)")
        held = sum(s[f"dem.wall_force.{w}.z"] for w in WALLS)[tail(s)].mean()
        checks.near(f"{name}: the walls hold it with (i/i_c - 1) of its weight in water [N]",
                    held, (gradient / critical - 1) * buoyant, 0.15)
        screen = s["dem.wall_force.z_max.z"][tail(s)].mean()
        checks.true(f"{name}: the screen on top carries most of it", screen > 0.5 * held,
                    f"({screen:.3g} of {held:.3g} N)")

loaded, fixed = rows["down_loaded"], rows["down_fixed"]
area = loaded["dem.wall_position.x_max"] - loaded["dem.wall_position.x_min"]
area = area * (loaded["dem.wall_position.y_max"] - loaded["dem.wall_position.y_min"])
half = slice(len(loaded["time"]) // 2, None)
top = loaded["dem.wall_force.z_max.z"][half] / area[half]
checks.near("down_loaded: the servo holds the top wall at 10 kPa while fines leave (mean of the second half) [Pa]",
            top.mean(), 1e4, 0.01)
checks.true("down_loaded: within 3 % at every row of the second half", np.abs(top / 1e4 - 1).max() < 0.03,
            f"({np.abs(top / 1e4 - 1).max():.2%})")
# In the confined cell the servo holds every wall it moves, and the fluid sees the walls:
# the grains carry the pressure drop over the walls' section, not the fluid's (water
# passing beside the specimen would leave them the share of the walls' section in the
# fluid's), as between fixed walls.
confined = rows["down_confined"]
half = slice(len(confined["time"]) // 2, None)
for wall in ("x_min", "y_max", "z_max"):
    axis = "xyz".index(wall[0])
    across = [a for a in "xyz" if a != wall[0]]
    area = np.prod([confined[f"dem.wall_position.{a}_max"] - confined[f"dem.wall_position.{a}_min"] for a in across], axis=0)
    stress = np.abs(confined[f"dem.wall_force.{wall}.{wall[0]}"]) / area
    checks.near(f"down_confined: the servo holds {wall} at 50 kPa (mean of the second half) [Pa]", stress[half].mean(),
                5e4, 0.02)
fluid_box = quick["fluid"]["domain"]
fluid_section = np.prod([fluid_box["max"][a] - fluid_box["min"][a] for a in (0, 1)])
for name in ("down_fixed", "down_confined"):
    s = rows[name]
    walls_section = ((s["dem.wall_position.x_max"] - s["dem.wall_position.x_min"])
                     * (s["dem.wall_position.y_max"] - s["dem.wall_position.y_min"]))
    last = tail(s)
    drop = (s["fluid.pressure.z_max"] - s["fluid.pressure.z_min"])[last]
    push = -(s["particles.fluid_force.z"] - 1000 * 9.81 * s["particles.volume"])[last]
    ratio = (push / (drop * walls_section[last])).mean()
    checks.near(f"{name}: the grains carry the pressure drop over the walls' section (walls at "
                f"{walls_section[-1] / fluid_section:.3f} of the fluid's)", ratio, 1.0, 0.02)
checks.true("down_confined: its side walls moved in by more than 1 % of the section",
            rows["down_confined"]["dem.wall_position.x_max"][-1] - rows["down_confined"]["dem.wall_position.x_min"][-1]
            < 0.995 * (fluid_box["max"][0] - fluid_box["min"][0]))
# Removing grains drops LAMMPS's ghost grains; the contacts read after it, across the
# ranks' boundary too, are those one rank finds.
contacts = {name: rows[name]["dem.contacts.count"][half].mean() for name in ("down_fixed", "down_two_ranks")}
checks.near("down_two_ranks: the contacts in the second half's rows as on one rank", contacts["down_two_ranks"],
            contacts["down_fixed"], 0.03)
# What holds the fines, measured: the slices' erosion, counted per grain by the slots the
# screen emptied, adds up to the screen's own tally, on one rank and on two; the
# skeleton's narrowest throat is that of three touching coarse grains, (2/sqrt(3) - 1) D,
# less their overlaps (at 2e8 Pa and 10 kPa 0.7 %); a fine that left has moved.
CLOSE_TRIANGLE = (2 / 3 ** 0.5 - 1) * quick["dem"]["particles"][0]["diameter"]
for name in ("down_fixed", "down_two_ranks"):
    s = rows[name]
    ratio, ends, interior, share = (s[k] for k in ("erosion.ratio", "erosion.ends_ratio", "erosion.interior_ratio",
                                                   "erosion.ends_share"))
    both = (ends > 0) & (interior > 0)
    balance = share[both] * ratio[both] / ends[both] + (1 - share[both]) * ratio[both] / interior[both]
    checks.true(f"{name}: the end slices' and the interior's erosion add up to the screen's tally in every row "
                f"(within 1e-6)", both.sum() > 5 and np.abs(balance - 1).max() < 1e-6,
                f"({both.sum()} rows, largest miss {np.abs(balance - 1).max() if both.any() else float('nan'):.2g})")
    narrowest = harness.summary(folders[name])["stages"]["seepage"]["throats"]["begin"]["constriction_quantiles"][0]
    checks.true(f"{name}: the narrowest throat is a close triangle's, less 2 % for the soft grains' overlaps, "
                f"and no more than 10 % wider (hundreds of throats: some are nearly close triangles)",
                0.98 * CLOSE_TRIANGLE <= narrowest <= 1.1 * CLOSE_TRIANGLE,
                f"({narrowest * 1e3:.4f} mm against {CLOSE_TRIANGLE * 1e3:.4f} mm)")
    eroded_share = (s["erosion.eroded_count"][-1] - s["erosion.eroded_count"][0]) / s["dem.count.fine"][0]
    checks.true(f"{name}: the fines that moved farther than their diameter include those that left",
                s["fines.moved_share"][-1] >= eroded_share, f"({s['fines.moved_share'][-1]:.3f}, {eroded_share:.3f} left)")

for name, s in rows.items():
    print(f"{name}: erosion ratio {s['erosion.ratio'][-1]:.3f}, void ratio {s['specimen.void_ratio'][0]:.4f} -> "
          f"{s['specimen.void_ratio'][-1]:.4f}, k {s['seepage.permeability_cm_per_s'][-1]:.2f} cm/s "
          f"({s['seepage.permeability_over_ergun'][-1]:.2f} of Ergun's, Re {s['seepage.reynolds_number'][-1]:.0f})")
checks.finish()
