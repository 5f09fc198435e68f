#!/usr/bin/env bash
# The peer comparisons (docs/peers.md): installs the peers into target/peers-venv with pip,
# builds our benches and runs the same cases through both, one thread each: the MMA update
# against mmapy (mma_peer.py) and the end-shear plate's Newton solve against Kratos
# (shell_peer.py). Each writes its section under target/peers/; this script assembles them.
# Usage: bash scripts/peers/run.sh [repeats]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
venv="$root/target/peers-venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet "mmapy==0.3.1" numpy \
    "KratosMultiphysics==10.4.4" "KratosStructuralMechanicsApplication==10.4.4" \
    "KratosLinearSolversApplication==10.4.4"
cargo build --release -p lce-opt --example bench_mma
cargo build --release -p lce-fem --example peer_end_shear
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 RAYON_NUM_THREADS=1
"$venv/bin/python" "$root/scripts/peers/mma_peer.py" "$@"
"$venv/bin/python" "$root/scripts/peers/shell_peer.py" "$@"
{
    cat <<'HEAD'
# Peers, side by side

Each comparison runs the same cases through a peer and through lce-design in one
run of `scripts/peers/run.sh`, one thread each, on the project's machine. The
script installs the peers into a virtual environment under `target/peers-venv`
with pip and rewrites this file; it takes minutes and is not part of CI:

```
bash scripts/peers/run.sh [repeats]
```

HEAD
    cat target/peers/mma.md
    echo
    cat target/peers/kratos.md
} > docs/peers.md
