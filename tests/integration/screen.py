"""Screen: the open floor holds the coarse grains and lets the fines through; the fines
that pass are removed and counted, by number and by mass, and none while it is closed (the
fines still in its plane or past it when it closes are counted as it closes, once)."""
import numpy as np
import harness

args = harness.arguments()
checks, out = harness.run_scene(args, "cases/validation/screen.yaml")
pour, sieve, closed = (harness.series(out, s) for s in ("pour", "sieve", "closed_again"))
fine_mass = 2720 * np.pi / 6 * 0.002 ** 3

coarse0, fine0 = pour["dem.count.coarse"][-1], pour["dem.count.fine"][-1]
checks.true("nothing removed while the floor is a wall", pour["dem.removed.fine.count"][-1] == 0)
checks.true("no coarse grain lost", sieve["dem.count.coarse"][-1] == coarse0 and sieve["dem.removed.coarse.count"][-1] == 0,
            f"({coarse0:.0f} coarse)")
removed = sieve["dem.removed.fine.count"]
checks.true("every fine grain still there or counted",
            sieve["dem.count.fine"][-1] + removed[-1] == fine0, f"({sieve['dem.count.fine'][-1]:.0f} + {removed[-1]:.0f} of {fine0:.0f})")
checks.near("removed mass = removed count x grain mass", sieve["dem.removed.fine.mass"][-1], removed[-1] * fine_mass, 1e-9)
checks.true("the count only grows", np.all(np.diff(removed) >= 0))
checks.true("most fines fall through an open floor of sparse coarse grains", removed[-1] > 0.5 * fine0,
            f"({removed[-1]:.0f} of {fine0:.0f})")
# The fines still in the screen's plane or past it when it closes have left the specimen:
# counted as the stage begins (the wall would otherwise close on them), then nothing more.
in_transit = closed["dem.removed.fine.count"][0] - removed[-1]
checks.true("closed again: the fines in transit counted once, then nothing more removed",
            np.ptp(closed["dem.removed.fine.count"]) == 0 and 0 <= in_transit < 0.05 * fine0,
            f"({in_transit:.0f} in transit of {fine0:.0f})")
checks.true("the shared memory holds only the particles left",
            closed["particles.volume"][-1] < pour["particles.volume"][-1] - 0.5 * fine0 * np.pi / 6 * 0.002 ** 3)
checks.reference("screen", {"removed_fines": float(removed[-1])}, 0.1)
checks.finish()
