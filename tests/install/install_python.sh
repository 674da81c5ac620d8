#!/usr/bin/env bash
# Installs the built project to a temporary prefix and imports the Python package from
# the prefix's Python path only (not the build tree): a model, an evaluation on the twin
# and one environment step. Usage: install_python.sh BUILD_DIR PYTHON
set -euo pipefail
build=$1; python=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
site=$(dirname "$(dirname "$(find "$work/prefix" -name '_biped*.so' | head -n1)")")
[ -d "$site/biped" ] || { echo "install_python: no biped package under $work/prefix" >&2; exit 1; }
cd "$work"  # no source tree here: the package finds its data files in the prefix
env -u PYTHONPATH PYTHONPATH="$site" PYTHONDONTWRITEBYTECODE=1 "$python" - <<'PY'
import os
import biped, biped.gym
assert os.path.dirname(biped.__file__).startswith(os.getcwd()), biped.__file__
m = biped.Model.load(biped.data_file("models/paper_biped.yaml"))
r = biped.evaluate(model=m, policy="lqr", episodes=3, seed=1, plant="analytic", duration=2)
assert r["success_rate"] == 1, r
env = biped.gym.BalanceEnv(model=m)
obs, info = env.reset(seed=3)
obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
print("install_python: imported from", os.path.dirname(biped.__file__), "; evaluate and BalanceEnv ran")
PY
