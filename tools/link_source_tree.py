"""Make the venv import hybridtrav from the source tree (a .pth file), like an editable install.

The development build places the compiled _core module beside the Python sources, so the tests run
against the code being edited without reinstalling. PYTHONPATH still takes precedence, which lets a
second checkout (a git worktree) use the same venv.
"""

import sys
import sysconfig
from pathlib import Path

source = Path(sys.argv[1]).resolve()
site_packages = Path(sysconfig.get_paths()["purelib"])
(site_packages / "hybridtrav-source-tree.pth").write_text(f"{source}\n")
print(f"venv imports hybridtrav from {source}")
