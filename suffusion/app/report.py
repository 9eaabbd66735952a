"""What `cfddem report` shows of a suffusion run beside its stages (cfddem.applications):
the triaxial figures of every shear."""
import cfddem.applications as applications


@applications.report_table
def triaxial(run):
    figures = run.triaxial
    return None if figures.empty else ("Triaxial figures", figures, "label")
