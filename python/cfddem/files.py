"""Opening a run's files for reading."""
import pathlib

import h5py


class RunError(Exception):
    """A folder or a file in it that is not what a run writes."""


def read_h5(path):
    """results.h5 for reading, also while the run still writes it (HDF5's file locking off)."""
    try:
        return h5py.File(path, "r", locking=False)
    except OSError as e:
        raise RunError(f"{path}: HDF5 cannot read it ({e}); a damaged file is rebuilt by `cfddem resume`") from e


def is_run(folder):
    """Whether `folder` is a run folder of `cfddem run` (it has its summary and case)."""
    folder = pathlib.Path(folder)
    return (folder / "summary.json").is_file() and (folder / "case.yaml").is_file()
