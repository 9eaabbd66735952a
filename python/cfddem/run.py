"""One run folder: its case, its summary and each stage's rows, profiles and snapshots."""
import json
import math
import pathlib

import pandas as pd
import xarray as xr
import yaml

from .files import RunError, read_h5
from .snapshot import Snapshot, cell_centres
from .units import unit_of


class Stage:
    """One stage as it ran: `label` its name in the results (a branch's own, e.g.
    shear_100kPa), `name` the case's stage it runs, `confining_pressure` its branch's value
    [Pa] (NaN for a shared stage), `spec` the case's entry for it, `summary` its summary."""

    def __init__(self, run, label, summary):
        self.run, self.label, self.summary = run, label, summary
        self.name = summary.get("stage", label)
        self.confining_pressure = float(summary.get("confining_pressure", math.nan))
        self.spec = next((s for s in run.case["stages"] if s["name"] == self.name), {})

    def __repr__(self):
        return f"<cfddem.Stage {self.label} of {self.run.folder}>"

    @property
    def branch(self):
        """Whether the stage runs once per confining pressure."""
        return not math.isnan(self.confining_pressure)

    def has(self, section):
        """Whether the case gives this stage a section of that name (`seepage`, `loading`, ...)."""
        return section in self.spec

    @property
    def series(self):
        """The stage's rows: time [s] as the index, a column per quantity; the units are in
        `series.attrs["units"]` (and `cfddem.unit_of(column)`)."""
        with read_h5(self.run.results) as h5:
            group = h5.get(f"stages/{self.label}/series")
            if group is None:
                raise RunError(f"{self.run.results}: no rows of stage {self.label}")
            frame = pd.DataFrame({name: group[name][()] for name in group})
        frame = frame.set_index("time").sort_index(axis=1)
        frame.attrs["units"] = {c: unit_of(c) for c in frame.columns} | {"time": "s"}
        return frame

    def arrays(self):
        """The stage's rows as {column: numpy array}, `time` among them (for numpy code)."""
        return {name: values.to_numpy() for name, values in self.series.reset_index().items()}

    def column(self, name):
        """One column of the rows as a Series over time, NaN rows (lost to a damaged file)
        left out."""
        return self.series[name].dropna()

    @property
    def profiles(self):
        """The fluid's layer averages along z at the stage's end (an xarray Dataset over the
        cells' centres z [m]), or None for a stage without fluid."""
        with read_h5(self.run.results) as h5:
            group = h5.get(f"stages/{self.label}/profiles")
            if group is None:
                return None
            # Named "z.<quantity>" in the file: along z is what they are.
            values = {name.removeprefix("z."): group[name][()] for name in group}
        z = cell_centres(self.run.case["fluid"], 2)
        units = {"pressure": "Pa above hydrostatic", "porosity": "-", "superficial_velocity": "m/s"}
        return xr.Dataset({k: ("z", v, {"units": units.get(k, "")}) for k, v in values.items()},
                          coords={"z": ("z", z, {"units": "m"})})

    @property
    def snapshots(self):
        """The stage's snapshots in time order (particles, contacts and the fluid's cells)."""
        with read_h5(self.run.results) as h5:
            group = h5.get(f"stages/{self.label}/snapshots")
            names = sorted(group) if group is not None else []
            return [Snapshot(self, name, group[name]) for name in names]

    @property
    def triaxial(self):
        """The stage's triaxial figures (peak and residual friction angle, ...) when it sheared."""
        return self.summary.get("triaxial", {})


class Run:
    """A run folder of `cfddem run`: `case` is the resolved case, `summary` summary.json."""

    def __init__(self, folder):
        self.folder = pathlib.Path(folder)
        self.results = self.folder / "results.h5"
        try:
            self.case = yaml.safe_load((self.folder / "case.yaml").read_text())
            self.summary = json.loads((self.folder / "summary.json").read_text())
        except (OSError, ValueError, yaml.YAMLError) as e:
            raise RunError(f"{self.folder}: not a readable run folder ({e})") from e
        # summary.json keeps the order the stages ran in (HDF5 lists them by name).
        self._stages = [Stage(self, label, s) for label, s in self.summary.get("stages", {}).items()]

    def __repr__(self):
        return f"<cfddem.Run {self.folder} ({self.status}, {len(self._stages)} stages)>"

    @property
    def name(self):
        return self.case.get("name", self.folder.name)

    @property
    def status(self):
        return self.summary.get("status")

    def stage(self, label):
        """The stage of that label; a name the case plans per pressure needs its branch's label."""
        for s in self._stages:
            if s.label == label:
                return s
        raise KeyError(f"{self.folder}: no stage {label}; it has {', '.join(self.labels) or 'none'}")

    @property
    def labels(self):
        return [s.label for s in self._stages]

    def stages_with(self, section):
        """The stages that ran with that case section (`seepage`, `loading`, ...), in order."""
        return [s for s in self._stages if s.has(section)]

    def branches(self):
        """{confining pressure [Pa]: [its stages]} in the order they ran."""
        out = {}
        for s in self._stages:
            if s.branch:
                out.setdefault(s.confining_pressure, []).append(s)
        return out

    @property
    def stages(self):
        """One row per stage as it ran: what it runs, its branch's pressure, how it ended,
        its length, steps and wall times, and its last row's headline values."""
        rows = []
        for s in self._stages:
            summary = s.summary
            rows.append({"label": s.label, "stage": s.name, "confining_pressure": s.confining_pressure,
                         "fluid": bool(s.spec.get("fluid", True)), "ended_by": summary.get("ended_by"),
                         "time": summary.get("final", {}).get("time", math.nan), "steps": summary.get("steps"),
                         "timestep": summary.get("timestep"), "youngs_modulus": summary.get("youngs_modulus"),
                         "wall_time": summary.get("wall_time"), "dem_wall_time": summary.get("dem_wall_time"),
                         "fluid_wall_time": summary.get("fluid_wall_time"),
                         "core_hours": summary.get("cost", {}).get("core_hours"),
                         "warnings": len(summary.get("warnings", []))})
        return pd.DataFrame(rows).set_index("label") if rows else pd.DataFrame()

    @property
    def triaxial(self):
        """The triaxial figures of every stage that sheared, a row per stage, with its pressure."""
        rows = [{"label": s.label, "confining_pressure": s.confining_pressure, **s.triaxial}
                for s in self._stages if s.triaxial]
        return pd.DataFrame(rows).set_index("label") if rows else pd.DataFrame()

    @property
    def findings(self):
        """The stability and accuracy figures `cfddem check` gave for the case."""
        return pd.DataFrame(self.summary.get("stability", []))

    @property
    def timeline(self):
        """Every stage's rows one after the other, a `label` column saying whose."""
        frames = []
        for s in self._stages:
            frame = s.series.reset_index()
            frame.insert(0, "label", s.label)
            frames.append(frame)
        return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()

    def warnings(self):
        """[(stage label, warning)] from every stage's summary."""
        return [(s.label, w) for s in self._stages for w in s.summary.get("warnings", [])]

    def pictures(self):
        """The PNGs `cfddem render` wrote (pictures/), by name."""
        return sorted((self.folder / "pictures").glob("*.png"))

