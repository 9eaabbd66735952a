"""The unit of a column of results.h5, from the quantity its name says it measures: a
column's name is dotted (`dem.wall_force.z_max.z`, `specimen.layer.3.void_ratio`), and
the part nearest its end that names a quantity gives the unit. SI everywhere, except
where a name says otherwise (`..._cm_per_s`)."""

# A part of a name ending in the first of these gives its unit.
QUANTITIES = [
    ("_cm_per_s", "cm/s"),
    ("stress_error", "-"),
    ("flow_rate", "m3/s"), ("inflow", "m3/s"),
    ("rate", "1/s"),
    ("time", "s"),
    ("angle", "deg"),
    ("strain", "-"), ("ratio", "-"), ("ratio_measured", "-"), ("fraction", "-"), ("deviation", "-"), ("share", "-"), ("number", "-"),
    ("porosity", "-"), ("count", "-"), ("particles", "-"), ("strong", "-"), ("weak", "-"), ("gradient", "-"),
    ("courant", "-"), ("convection", "-"), ("over_ergun", "-"),
    ("stress", "Pa"), ("pressure", "Pa"),
    ("force", "N"),
    ("velocity", "m/s"), ("speed", "m/s"),
    ("position", "m"), ("diameter", "m"), ("mean_z", "m"),
    ("mass", "kg"),
    ("volume", "m3"),
    ("energy", "J"),
]


def unit_of(column):
    """The column's unit ('-' for a ratio or a count), or '' when no part of its name
    names a quantity."""
    for part in reversed(column.split(".")):
        for ending, unit in QUANTITIES:
            if part.endswith(ending):
                return unit
    return ""
