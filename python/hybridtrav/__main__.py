"""`python -m hybridtrav` runs the command line interface."""

from hybridtrav.cli.app import app

app(prog_name="hybridtrav")
