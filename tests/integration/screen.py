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
checks.reference("screen", {"removed_fines": float(removed[-1])})

# The sieve again, up to 1 s, ended by the end of its erosion: not while the fines are
# still on their way to the screen, nor while they pour through it; within a row of the
# first moment the last window's erosion fell below the rate, after it had been above.
rate, window = 0.2, 0.02
rc, err, until = harness.run(args, "cases/validation/screen.yaml", args.work + "_until", "stages[1].duration=1.0",
                             "stages[1].output_interval=0.002",
                             f"stages[1].until_erosion_stops={{rate: {rate}, window: {window}}}")
checks.true("the run with the erosion end rule completes", rc == 0, err[-400:])
if rc == 0:
    sieved = harness.summary(until)["stages"]["sieve"]
    rows = harness.series(until, "sieve")
    # The rule looks once per row (no fluid, no moving walls), from the first after the start.
    t, ratio = rows["dem.time"][1:], rows["erosion.ratio"][1:]
    back = np.searchsorted(t, t - window + 1e-9, side="right") - 1  # the last row a window back
    windowed = np.where(back >= 0, (ratio - ratio[np.maximum(back, 0)]) / np.maximum(t - t[np.maximum(back, 0)], 1e-12),
                        np.nan)
    started = np.nonzero(windowed >= rate)[0]
    stopped = [i for i in range(len(t)) if started.size and i > started[0] and windowed[i] < rate]
    checks.true("the stage ended by its erosion rule, before its 1 s", sieved["ended_by"] == "until_erosion_stops"
                and t[-1] < rows["dem.time"][0] + 0.9, f"({sieved['ended_by']} at {t[-1]:.3f} s)")
    checks.true("it did not end before the erosion had started and stopped",
                bool(started.size) and bool(stopped) and t[-1] >= t[stopped[0]] - 1e-9 and t[-1] <= t[stopped[0]] + 0.002 + 1e-9,
                f"(ended at {t[-1]:.4f} s, rows say it stopped at {t[stopped[0]] if stopped else float('nan'):.4f} s)")
    checks.near("by then nearly all it would erode by the end of 0.2 s", ratio[-1], sieve["erosion.ratio"][-1], 0.05)
checks.finish()
