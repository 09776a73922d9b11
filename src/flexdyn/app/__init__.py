"""The boundary: command line, vehicle files, units, plots and the HTML report.

Only this package imports pint, matplotlib and the CLI machinery.
"""
