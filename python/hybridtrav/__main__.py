"""`python -m hybridtrav` runs the command line interface."""

from hybridtrav.cli import app

app(prog_name="hybridtrav")
