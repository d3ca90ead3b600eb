"""The ``hybridtrav`` command line: parses arguments, calls the library, prints (see cli/app.py)."""

from hybridtrav import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(__name__, {"hybridtrav.cli.app": "app"})
