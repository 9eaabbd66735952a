"""The chaos campaign's short form (scripts/chaos_campaign.py; its long form is in the
README): one quick specimen from the prepared_specimen fixture's preparation (the
campaign test's strong specimen, seepage at i = 3.2 for 0.15 s, short consolidation and
shear), run as a campaign undisturbed and then under three faults from a fixed seed,
SIGKILL or SIGSTOP-then-SIGCONT to its coupler, dem_proc or fluid process at random
moments, the campaign taken up again until the specimen completed.
Known answers: the specimen completes; every stage that ran to its end before its first
take-up equals the undisturbed run's to the bit; the erosion ratio after a take-up is
within the tolerance of the campaign reference (three times its spread under a 1e-8
change of the modulus: the restart's first step is such a change); no process, segment,
socket or held lock is left."""
import json
import os
import shutil
import sys

import yaml

import harness

args = harness.arguments()
checks = harness.Checks()
shutil.rmtree(args.work, ignore_errors=True)
os.makedirs(args.work)
sys.path.insert(0, os.path.join(args.root, "scripts"))
import chaos_campaign  # noqa: E402

short = {"stages[seepage].duration": 0.15, "stages[consolidate].duration": 0.05, "stages[shear].duration": 0.02,
         "confining_pressures": [100000], "stages[seepage].seepage.hydraulic_gradient": 3.2,
         "supervision.checkpoint_interval": 1, **harness.QUICK_SOFT}
programme = os.path.join(args.work, "programme.yaml")
with open(programme, "w") as f:
    yaml.safe_dump({"case": os.path.join(args.root, harness.QUICK_CASE), "specimens": [{"name": "strong", "set": short}],
                    "from": {"run": harness.prepared_specimen(args), "stage": "confine"}}, f)
out = os.path.join(args.work, "chaos")
# The shear is too short for the reference's peak friction angle: the erosion ratio alone.
status = chaos_campaign.main([programme, "--out", out, "--faults", "3", "--seed", "20261220", "--gap", "2,4",
                              "--headline", "final_erosion_ratio", "--cfddem", args.cfddem])
with open(os.path.join(out, "chaos.json")) as f:
    report = json.load(f)
strong = report["rounds"]["disturbed"]["strong"]
checks.true("three faults sent", report["faults"] == 3, f"({report['by_signal']}, {report['by_process']})")
checks.true("the specimen completed, taken up as often as its runs were killed",
            report["campaign_starts"] >= 1 + min(1, report["by_signal"].get("SIGKILL", 0)),
            f"({report['campaign_starts']} campaign starts, {report['resumes']} resumes)")
checks.true("every stage before the first take-up equal to the undisturbed run's, to the bit",
            not strong["unequal_values"], f"({strong['stages_equal_to_the_bit']}; unequal: {strong['unequal_values']})")
erosion = strong["headline"].get("final_erosion_ratio")
checks.true("the erosion ratio within the campaign reference's tolerance, or equal when nothing was taken up",
            (erosion is None and not strong["stages_after_a_take_up"]) or (erosion and erosion["ok"]), f"({erosion})")
checks.true("nothing left behind", not report["left_behind"], f"({report['left_behind']})")
checks.true("the driver's verdict", status == 0 and report["ok"])
checks.finish()
