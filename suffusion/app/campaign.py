"""What `cfddem campaign` does when a suffusion programme's specimens have run
(cfddem.applications): `cfddem analyse`'s figures and tables, and each specimen's
headline results in campaign.csv."""
import cfddem.applications as applications
import cfddem_analyse as analysis


@applications.campaign_analysis
def paper_figures(folder):
    """cfddem analyse's figures and tables over the campaign, and each specimen's columns."""
    return {spec["name"]: headline(spec) for spec in analysis.analyse(folder) or []}


def headline(spec):
    row = {key: spec[key] for key in ("fines_content", "hydraulic_gradient", "initial_void_ratio",
                                      "void_ratio_after_erosion")}
    seepage = spec.get("seepage", {})
    row["final_erosion_ratio"] = seepage.get("final_erosion_ratio")
    row["final_permeability_cm_per_s"] = seepage.get("final_permeability_cm_per_s")
    for pressure, shear_result in spec["shear"].items():
        row[f"peak_friction_angle_{pressure}"] = shear_result["summary"].get("peak_friction_angle")
        row[f"residual_friction_angle_{pressure}"] = shear_result["summary"].get("residual_friction_angle")
    for kind in ("peak", "residual"):
        if f"{kind}_envelope" in spec:
            row[f"{kind}_envelope_friction_angle"] = spec[f"{kind}_envelope"]["phi"]
            row[f"{kind}_envelope_cohesion"] = spec[f"{kind}_envelope"]["c"]
    return row
