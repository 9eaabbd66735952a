"""What an application of the engine (suffusion/, or one beside it) adds to the engine's
Python tools, registered from its own module:

- observers: what `cfddem sweep` compares between its variants, each a function
  (run, seen) that adds scalars and curves to `seen` (an Observed);
- campaign analyses: what `cfddem campaign` does once its runs are done, each a function
  of the campaign's folder that writes its figures there and gives each specimen's
  columns for campaign.csv ({specimen: {column: value}});
- picture windows: the stage `cfddem render` draws a run around (the specimen before it
  and after it, the fluid halfway through, its layers), each a function of a run that
  gives (that stage, a word for the pictures' names) or None.

The tools load every module named cfddem_app_*.py in their own folder (an application's
CMakeLists.txt copies its module there): the engine's tools name none of an
application's quantities."""
import importlib
import pathlib
import sys
from dataclasses import dataclass, field

OBSERVERS = []
CAMPAIGN_ANALYSES = []
PICTURE_WINDOWS = []


@dataclass
class Observed:
    """What one run shows, to compare with another run's: scalars {name: (value, how)},
    `how` "absolute" (their difference) or "relative" (over the reference's value); curves
    {name: (x, y, how)} compared on the reference's x, `how` "absolute" (largest and final
    difference) or "relative_to_peak" (largest difference over the reference's peak)."""
    scalars: dict = field(default_factory=dict)
    curves: dict = field(default_factory=dict)


def observer(function):
    """Registers function(run, seen) as an observer (usable as a decorator)."""
    OBSERVERS.append(function)
    return function


def campaign_analysis(function):
    """Registers function(folder) -> {specimen: {column: value}} (usable as a decorator)."""
    CAMPAIGN_ANALYSES.append(function)
    return function


def picture_window(function):
    """Registers function(run) -> (cfddem.Stage, word) or None (usable as a decorator)."""
    PICTURE_WINDOWS.append(function)
    return function


def window_of(run):
    """The first registered picture window that `run` has, or None (its first and last
    snapshots are drawn then)."""
    return next((w for w in (f(run) for f in PICTURE_WINDOWS) if w), None)


def load(folder=None):
    """Imports every application module (cfddem_app_*.py) of `folder`, by default the
    running tool's own, once."""
    folder = pathlib.Path(folder or pathlib.Path(sys.argv[0]).resolve().parent)
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))
    for path in sorted(folder.glob("cfddem_app_*.py")):
        importlib.import_module(path.stem)


def observe(run):
    """Everything the registered observers see of `run` (a cfddem.Run)."""
    seen = Observed()
    for function in OBSERVERS:
        function(run, seen)
    return seen


def analyse_campaign(folder):
    """Every registered analysis over the campaign's folder: {specimen: {column: value}}."""
    columns = {}
    for function in CAMPAIGN_ANALYSES:
        for specimen, values in (function(folder) or {}).items():
            columns.setdefault(specimen, {}).update(values)
    return columns
