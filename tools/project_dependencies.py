"""Print the runtime dependencies declared in pyproject.toml, one per line (for `pip install -r`).

Keeps pyproject.toml the single place where dependencies are listed, while the development venv
installs them without building the package itself.
"""

import sys
import tomllib
from pathlib import Path

pyproject = Path(__file__).resolve().parent.parent / "pyproject.toml"
with pyproject.open("rb") as f:
    project = tomllib.load(f)["project"]
extras = sys.argv[1:]
for requirement in project["dependencies"]:
    print(requirement)
for extra in extras:
    for requirement in project["optional-dependencies"][extra]:
        print(requirement)
