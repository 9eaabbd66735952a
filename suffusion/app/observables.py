"""What `cfddem sweep` compares of a suffusion run (cfddem.applications): the erosion
curve, the final erosion ratio and permeability and the void ratio's change in seepage;
each shear's friction angles and q - axial strain curve. Every module of suffusion/app/
is installed beside the tools as cfddem_app_suffusion_<module>.py."""
import cfddem.applications as applications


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
