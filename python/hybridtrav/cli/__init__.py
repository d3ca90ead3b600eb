"""The ``hybridtrav`` command line: parses arguments, calls the library, prints.

The typer application is ``hybridtrav.cli.app.app`` (the console script's entry point). It is not
re-exported here: a package attribute ``app`` would be replaced by the submodule ``cli.app`` as soon
as that is imported, so ``from hybridtrav.cli import app`` would give the module or the application
depending on import order.
"""
