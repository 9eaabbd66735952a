"""What an application of the engine (suffusion/, or one beside it) adds to the engine's
Python tools, registered from its own module:

- observers: what `cfddem sweep` compares between its variants, each a function
  (run, seen) that adds scalars and curves to `seen` (an Observed);
- campaign analyses: what `cfddem campaign` does once its runs are done, each a function
  of the campaign's folder that writes its figures there and gives each specimen's
  columns for campaign.csv ({specimen: {column: value}});
- picture windows: the stage `cfddem render` draws a run around (the specimen before it
  and after it, the fluid halfway through), each a function of a run that gives (that
  stage, a word for the pictures' names) or None;
- pictures: an application's own, drawn by `cfddem render` after the engine's, each a
  function (run, folder) that draws into the folder and gives the paths it wrote;
- report tables: what `cfddem report` shows of a run beside its stages, each a function
  of a run that gives (title, DataFrame, the name of its index) or None.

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
PICTURES = []
REPORT_TABLES = []


@dataclass
class Observed:
    """What one run shows, to compare with another run's: scalars {name: (value, how)},
    `how` "absolute" (their difference) or "relative" (over the reference's value); curves
    {name: (x, y, how)} compared on the reference's x, `how` "absolute" (largest and final
    difference) or "relative_to_peak" (largest difference over the reference's peak)."""
    scalars: dict = field(default_factory=dict)
    curves: dict = field(default_factory=dict)


def _registration(table):
    """A decorator that appends the function it is given to `table` and gives it back."""
    def register(function):
        table.append(function)
        return function
    return register


observer = _registration(OBSERVERS)                  # function(run, seen)
campaign_analysis = _registration(CAMPAIGN_ANALYSES)  # function(folder) -> {specimen: {column: value}}
picture_window = _registration(PICTURE_WINDOWS)       # function(run) -> (cfddem.Stage, word) or None
picture = _registration(PICTURES)                     # function(run, folder) -> [paths written]
report_table = _registration(REPORT_TABLES)           # function(run) -> (title, DataFrame, index name) or None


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


def draw_pictures(run, folder):
    """Every registered application picture of `run`, into `folder`: the paths written."""
    return [path for function in PICTURES for path in function(run, folder)]


def tables_of(run):
    """Every registered report table that `run` has: [(title, DataFrame, index name)]."""
    return [t for t in (function(run) for function in REPORT_TABLES) if t]
