"""The ``hybridtrav`` command line: parses arguments, calls the library, prints (see cli/app.py)."""

from hybridtrav import lazy_exports

__all__ = ["app"]
__getattr__, __dir__ = lazy_exports(__name__, {"app": "hybridtrav.cli.app"})
