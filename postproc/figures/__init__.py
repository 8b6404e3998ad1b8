"""One module per figure of docs/physics.md section 8; each make*(..., out_base) writes
out_base.pdf/.png/.csv (the plotted numbers, long format: panel, series, x_name, x,
y_name, y [, extra columns]; fig04: panel, series, quantity, t, z, value) and
returns the paths."""
from . import (fig02, fig03, fig04, fig05, fig06, fig07, fig08, fig09, fig10, fig11_12, fig13,  # noqa: F401
               fig14, fig15_16, fig17, fig18_19, fig20, fig21, fig_backends, figS3)

FIGURES = {"2": fig02.make, "3": fig03.make, "4": fig04.make, "5": fig05.make, "6": fig06.make,
           "9": fig09.make, "13": fig13.make, "15": fig15_16.make15, "16": fig15_16.make16,
           "18": fig18_19.make18, "19": fig18_19.make19, "7": fig07.make, "8": fig08.make,
           "10": fig10.make, "11": fig11_12.make11, "12": fig11_12.make12, "14": fig14.make,
           "17": fig17.make, "20": fig20.make, "21": fig21.make, "S1": fig_backends.make, "S2": fig_backends.make, "S3": figS3.make}
