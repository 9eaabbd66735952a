"""What `cfddem report` shows of a suffusion run beside its stages (cfddem.applications):
the triaxial figures of every shear, and what held the fines in every seepage as it began
and as it ended."""
import pandas as pd

import cfddem.applications as applications

# The row's column, and what the table calls it.
HOLDS = {
    "erosion.ratio": "erosion ratio",
    "erosion.interior_ratio": "interior erosion ratio",
    "erosion.ends_share": "share of the loss from the end slices",
    "throats.wider_than_fine_share": "throats wider than a fine",
    "throats.fines_joined_share": "fines joined to the outlet",
    "fines.moved_share": "fines moved over their diameter",
    "fines.without_contact_share": "fines without a contact",
    "fines.stress_share": "fines' share of the contact stress",
}


@applications.report_table
def triaxial(run):
    figures = run.triaxial
    return None if figures.empty else ("Triaxial figures", figures, "label")


@applications.report_table
def what_holds_the_fines(run):
    rows = []
    for stage in run.stages_with("seepage"):
        series = stage.series
        if "throats.fines_joined_share" not in series:
            continue
        for when, index in (("begin", 0), ("end", -1)):
            rows.append({"stage": f"{stage.label} ({when}, t = {series.index[index]:.3f} s)"}
                        | {name: series[column].iloc[index] for column, name in HOLDS.items()})
    if not rows:
        return None
    return "What held the fines (docs/erosion.md)", pd.DataFrame(rows).set_index("stage"), "stage"
