"""Reading cfddem's run folders and campaigns: tables as pandas DataFrames, fields and
profiles as xarray Datasets.

    import cfddem
    run = cfddem.open("runs/specimen")          # a run folder (or a campaign folder)
    run.stages                                  # one row per stage as it ran
    run.stage("seepage").series                 # its rows, time as the index
    run.stage("seepage").snapshots[-1].particles

The layout of a run folder (results.h5, summary.json, case.yaml) is known here and
nowhere else in the project's Python: docs/results.md describes it for other readers."""
import pathlib

from .campaign import Campaign
from .files import RunError, is_run
from .run import Run, Stage
from .snapshot import Snapshot
from .units import unit_of

__all__ = ["open", "Run", "Campaign", "Stage", "Snapshot", "RunError", "unit_of", "is_run", "is_campaign"]


def is_campaign(folder):
    """Whether `folder` holds run folders (a campaign's, or a sweep's)."""
    folder = pathlib.Path(folder)
    return folder.is_dir() and not is_run(folder) and any(is_run(p) for p in folder.iterdir() if p.is_dir())


def open(folder):  # noqa: A001  (cfddem.open reads as the verb it is)
    """A Run for a run folder, a Campaign for a folder of run folders."""
    folder = pathlib.Path(folder)
    if is_run(folder):
        return Run(folder)
    if is_campaign(folder):
        return Campaign(folder)
    raise RunError(f"{folder}: neither a run folder (summary.json and case.yaml) nor a folder of run folders")
