"""An error inside OpenFOAM (here a linear solver it does not know, named in the case)
reaches the user with OpenFOAM's own text, which lists the solvers it does know; the run
ends as failed, with nothing of it left running and no segment or socket left."""
import glob
import os
import subprocess

import harness

args = harness.arguments()
checks = harness.Checks()
out = args.work
cmd = [args.cfddem, "run", os.path.join(args.root, "cases/validation/settling.yaml"), "--out", out,
       "--set", "fluid.solver=openfoam", "--set", "fluid.openfoam.pressure_solver=NoSuchSolver"]
coupler = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
_, err = coupler.communicate(timeout=120)
checks.true("coupler exits with 1", coupler.returncode == 1, f"(got {coupler.returncode})")
checks.true("message names the fluid process and the command", "cfd_openfoam failed on" in err,
            f"(said: {err.strip()[-600:]})")
checks.true("message carries OpenFOAM's text", "OpenFOAM: Unknown symmetric matrix solver type NoSuchSolver" in err)
checks.true("message lists the solvers OpenFOAM knows", "PCG" in err and "GAMG" in err)
checks.true("summary says failed", harness.summary(out)["status"] == "failed")
left = [p for p in subprocess.run(["pgrep", "-f", out], capture_output=True, text=True).stdout.split()
        if int(p) != os.getpid()]  # this script's own command line names the folder
checks.true("no process of the run left", not left, f"({left})")
checks.true("no shared-memory segment left", not glob.glob(f"/dev/shm/cfddem-*-{coupler.pid}"))
checks.true("no socket left in the run folder", not glob.glob(os.path.join(out, "*.ipc")))
checks.true("the OpenFOAM case is kept for a look",
            os.path.exists(os.path.join(out, "cfd", "openfoam", "system", "fvSolution")))
checks.finish()
