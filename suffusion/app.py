"""The suffusion programme's part in the engine's tools (cfddem.applications): what
`cfddem sweep` compares of a run (the erosion curve, the final erosion ratio and
permeability, the void ratio's change in seepage; each shear's friction angles and
q - axial strain curve), and what `cfddem campaign` does when its specimens have run
(`cfddem analyse`'s figures and tables, and each specimen's headline results in
campaign.csv), and the stage `cfddem render` draws a run around (its seepage).
Installed beside the tools as cfddem_app_suffusion.py."""
import cfddem.applications as applications
import cfddem_analyse as analysis


@applications.observer
def erosion(run, seen):
    for stage in run.stages_with("seepage"):
        series = stage.series
        t = series.index.to_numpy()
        seen.curves["erosion_ratio"] = (t - t[0], series["erosion.ratio"].to_numpy(), "absolute")
        final = stage.summary["final"]
        seen.scalars["final_erosion_ratio"] = (final["erosion.ratio"], "relative")
        seen.scalars["final_permeability_cm_per_s"] = (final["seepage.permeability_cm_per_s"], "relative")
        seen.scalars["void_ratio_change"] = (final["specimen.void_ratio"] - series["specimen.void_ratio"].iloc[0],
                                             "absolute")


@applications.observer
def shear(run, seen):
    for label in run.labels:
        stage = run.stage(label)
        if stage.triaxial:
            for angle in ("peak_friction_angle", "residual_friction_angle"):
                seen.scalars[f"{label}.{angle}"] = (stage.triaxial[angle], "absolute")  # degrees
            series = stage.series
            seen.curves[f"{label}.q"] = (series["triaxial.axial_strain"].to_numpy(),
                                         series["triaxial.deviatoric_stress"].to_numpy(), "relative_to_peak")


@applications.picture_window
def seepage(run):
    stages = run.stages_with("seepage")
    return (stages[0], "seepage") if stages else None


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
