"""One module per figure of SPEC section 8; each make*(..., out_base) writes
out_base.pdf/.png/.csv (the plotted numbers, long format: panel, series, x_name, x,
y_name, y [, extra columns]; fig04: panel, series, quantity, t, z, value) and
returns the paths."""
from . import fig02, fig04, fig05, fig06, fig09, fig13, fig15_16, fig18_19, fig_backends  # noqa: F401

FIGURES = {"2": fig02.make, "4": fig04.make, "5": fig05.make, "6": fig06.make,
           "9": fig09.make, "13": fig13.make, "15": fig15_16.make15, "16": fig15_16.make16,
           "18": fig18_19.make18, "19": fig18_19.make19,
           "S1": fig_backends.make}
