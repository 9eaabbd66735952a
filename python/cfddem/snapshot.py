"""One snapshot of a stage: its particles, its contacts and the fluid's cells."""
import numpy as np
import pandas as pd
import xarray as xr

from .files import read_h5


def cell_centres(fluid, axis):
    """The fluid cells' centres [m] along axis 0, 1 or 2 of the case's fluid grid."""
    lo, hi, n = fluid["domain"]["min"][axis], fluid["domain"]["max"][axis], fluid["cells"][axis]
    return lo + (np.arange(n) + 0.5) * (hi - lo) / n


class Snapshot:
    """`time` is the stage's clock [s], `timeline` the run's (stages one after another)."""

    def __init__(self, stage, name, group):
        """`group` is the snapshot's HDF5 group, open while the stage lists its snapshots."""
        self.stage, self.name = stage, name
        self.time, self.timeline = float(group.attrs["time"]), float(group.attrs["timeline"])
        self.has_fluid = "fluid" in group
        self._path = f"stages/{stage.label}/snapshots/{name}"

    def __repr__(self):
        return f"<cfddem.Snapshot {self.stage.label} {self.name} t = {self.time:.4g} s>"

    def _read(self, part):
        with read_h5(self.stage.run.results) as h5:
            group = h5.get(f"{self._path}/{part}")
            if group is None:
                return None, {}
            return {k: group[k][()] for k in group}, dict(group.attrs)

    @property
    def particles(self):
        """A row per grain: id, group (its name in the case), radius [m], x, y, z [m],
        vx, vy, vz [m/s] and the fluid's force on it fx, fy, fz [N]."""
        data, _ = self._read("particles")
        groups = [g["name"] for g in self.stage.run.case["dem"]["particles"]]
        frame = pd.DataFrame({"id": data["id"], "group": pd.Categorical.from_codes(data["type"] - 1, groups),
                              "radius": data["radius"]})
        for prefix, key in (("", "position"), ("v", "velocity"), ("f", "fluid_force")):
            for axis, name in enumerate("xyz"):
                frame[f"{prefix}{name}" if prefix else name] = data[key][:, axis]
        return frame.set_index("id")

    @property
    def contacts(self):
        """A row per contact: the two grains' ids, normal force [N], the pair's class
        (e.g. coarse-fine) and whether it is strong (normal force above the mean)."""
        data, attrs = self._read("contacts")
        classes = attrs.get("classes", "")
        classes = (classes.decode() if isinstance(classes, bytes) else str(classes)).split(",")
        ids = data["ids"].reshape(-1, 2)
        return pd.DataFrame({"a": ids[:, 0], "b": ids[:, 1], "normal_force": data["normal_force"],
                             "class": pd.Categorical.from_codes(data["class"], classes),
                             "strong": data["strong"].astype(bool)})

    @property
    def fluid(self):
        """The fluid's cells (an xarray Dataset over the cells' centres z, y, x [m]):
        porosity, pressure [Pa above hydrostatic] and velocity [m/s] (its last axis
        `component` x, y, z); None when the snapshot holds no fluid."""
        data, _ = self._read("fluid")
        if data is None:
            return None
        fluid = self.stage.run.case["fluid"]
        coords = {name: (name, cell_centres(fluid, axis), {"units": "m"}) for axis, name in enumerate("xyz")}
        coords["component"] = ["x", "y", "z"]
        cells = ("z", "y", "x")
        return xr.Dataset({"porosity": (cells, data["porosity"], {"units": "-"}),
                           "pressure": (cells, data["pressure"], {"units": "Pa above hydrostatic"}),
                           "velocity": (cells + ("component",), data["velocity"], {"units": "m/s"})},
                          coords=coords)
