"""A folder of run folders: a campaign's specimens (`cfddem campaign`) or a sweep's variants."""
import pathlib

import pandas as pd

from .files import RunError, is_run
from .run import Run


class Campaign:
    """`runs` holds each run folder's Run by its folder's name, in name order."""

    def __init__(self, folder):
        self.folder = pathlib.Path(folder)
        if not self.folder.is_dir():
            raise RunError(f"{self.folder}: no such folder")
        self.runs = {p.name: Run(p) for p in sorted(self.folder.iterdir()) if p.is_dir() and is_run(p)}

    def __repr__(self):
        return f"<cfddem.Campaign {self.folder} ({len(self.runs)} runs)>"

    def __getitem__(self, name):
        return self.runs[name]

    @property
    def specimens(self):
        """A row per run: campaign.csv as `cfddem campaign` wrote it (status, wall time and
        the headline results), or else each run's status, wall time and triaxial figures
        (`peak_friction_angle.shear_100kPa`, ...)."""
        if (self.folder / "campaign.csv").is_file():
            return pd.read_csv(self.folder / "campaign.csv").set_index("specimen")
        rows = []
        for name, run in self.runs.items():
            row = {"specimen": name, "status": run.status, "wall_time": run.summary.get("wall_time")}
            for label, figures in run.triaxial.iterrows():
                row |= {f"{key}.{label}": value for key, value in figures.items() if key != "confining_pressure"}
            rows.append(row)
        return pd.DataFrame(rows).set_index("specimen") if rows else pd.DataFrame()
