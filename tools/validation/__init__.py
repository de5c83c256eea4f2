"""The validation suite of tools/validate.py, one module per case (suite.py lists them)."""
import matplotlib

matplotlib.use("Agg")  # figures go to files; no display
