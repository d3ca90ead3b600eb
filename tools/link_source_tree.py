"""Make the venv import hybridtrav from the source tree (a .pth file), like an editable install.

The development build places the compiled _core module beside the Python sources, so the tests run
against the code being edited without reinstalling. PYTHONPATH still takes precedence, which lets a
second checkout (a git worktree) use the same venv.

It also writes the ``hybridtrav`` console script into the venv's bin/ (what ``pip install`` would
create from ``[project.scripts]``), so that after ``make demo`` a user can type ``.venv/bin/hybridtrav``.
"""

import os
import sys
import sysconfig
from pathlib import Path

source = Path(sys.argv[1]).resolve()
site_packages = Path(sysconfig.get_paths()["purelib"])
(site_packages / "hybridtrav-source-tree.pth").write_text(f"{source}\n")
print(f"venv imports hybridtrav from {source}")

script = Path(sysconfig.get_paths()["scripts"]) / "hybridtrav"
script.write_text(
    f"#!{sys.executable}\n"
    "from hybridtrav.cli.app import app\n"
    "app(prog_name='hybridtrav')\n"
)
os.chmod(script, 0o755)
print(f"console script {script}")
