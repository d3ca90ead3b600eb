#!/usr/bin/env bash
# Packaging check, as a user would install: `pip install .` into a fresh virtual environment, then a
# wheel built from the sdist; each must hold only the Python package and the _core module, and the
# installed `hybridtrav` command and module must work.
set -euo pipefail
python_system=${1:-python3}
torch_version=${2:-2.13.0}
root=$(cd "$(dirname "$0")/.." && pwd)
work="$root/build/package-check"
rm -rf "$work" && mkdir -p "$work"
cd "$work"

"$python_system" -m venv venv
venv/bin/python -m pip install -q "torch==$torch_version"

smoke() {
  (cd "$work" && venv/bin/hybridtrav --version && venv/bin/python - <<'PY'
import numpy as np, hybridtrav
grid = hybridtrav.GridMap(length=(2.0, 2.0), resolution=0.5)
grid.add_layer("elevation", fill=1.0)
assert grid["elevation"].shape == (4, 4) and float(grid["elevation"].sum()) == 16.0
print("installed hybridtrav works:", hybridtrav.__file__)
PY
  )
}

echo "== pip install . (fresh venv)"
venv/bin/python -m pip install -q "$root"
smoke

echo "== wheel built from the sdist"
"$root/.venv/bin/python" -m build --sdist --outdir "$work/dist" "$root" > "$work/sdist.log"
sdist=$(ls "$work"/dist/hybridtrav-*.tar.gz)
venv/bin/python -m pip wheel -q --no-deps -w "$work/wheels" "$sdist"
wheel=$(ls "$work"/wheels/hybridtrav-*.whl)
"$root/.venv/bin/python" - "$wheel" <<'PY'
import sys, zipfile
names = zipfile.ZipFile(sys.argv[1]).namelist()
stray = [n for n in names if not (n.startswith("hybridtrav/") or ".dist-info/" in n)]
assert not stray, f"wheel holds files outside the package: {stray[:10]}"
assert any(n.startswith("hybridtrav/_core") for n in names), "wheel lacks the _core module"
for data in ("hybridtrav/config/pipeline/default.yaml", "hybridtrav/config/semantic_costs.yaml",
             "hybridtrav/config/robots/warthog.yaml", "hybridtrav/models/erfnet_demo.pt"):
    assert data in names, f"wheel lacks the package data file {data}"
print(f"wheel ok: {len(names)} files, all under hybridtrav/")
PY
venv/bin/python -m pip install -q --force-reinstall --no-deps "$wheel"
smoke
