#!/usr/bin/env bash
# Regenerates the Gmsh meshes designs/meshes/*.msh from their sources designs/meshes/*.geo.
#
# Gmsh comes from PyPI's `gmsh` wheel (pinned below, so that the unstructured meshes come out
# as shipped), installed into a virtual environment under target/ (or $GMSH_VENV); where pip
# cannot install it, Debian's `gmsh` package is the fallback (another Gmsh version may mesh
# the unstructured surfaces differently). Each mesh is written as MSH 4.1, some also in
# binary, by
#
#   gmsh -2 -format msh41 -o NAME.msh NAME.geo            (ASCII)
#   gmsh -2 -format msh41 -bin -o NAME-binary.msh NAME.geo (binary)
#
# -2 meshes the surfaces (and their boundary curves); Gmsh then saves the elements of the
# physical groups only, which are all the .geo files define.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
meshes="$root/designs/meshes"
venv=${GMSH_VENV:-"$root/target/gmsh-venv"}
gmsh_version=4.15.2

if [ -x "$venv/bin/python" ] && "$venv/bin/python" -c 'import gmsh' 2>/dev/null; then
  gmsh=("$venv/bin/python" "$venv/bin/gmsh")
elif python3 -m venv "$venv" && "$venv/bin/pip" install --quiet "gmsh==$gmsh_version"; then
  # The wheel's `gmsh` script starts with `#!/usr/bin/env python`: run it with the venv's
  # interpreter, which has the gmsh module.
  gmsh=("$venv/bin/python" "$venv/bin/gmsh")
else
  echo "pip could not install gmsh $gmsh_version; falling back to Debian's gmsh" >&2
  if ! command -v gmsh >/dev/null; then
    apt-get update
    apt-get install -y gmsh
  fi
  gmsh=(gmsh)
fi
echo "Gmsh $("${gmsh[@]}" --version 2>&1 | tail -n 1)"

# NAME and whether a binary copy is written beside the ASCII one.
ascii_only=(cylinder-band moebius kirigami kirigami-coarse)
with_binary=(strip-quad strip-tri hemisphere-hole)

mesh() {
  local name=$1
  shift
  "${gmsh[@]}" -v 2 -2 -format msh41 "$@" "$meshes/$name.geo"
}
for name in "${ascii_only[@]}" "${with_binary[@]}"; do
  mesh "$name" -o "$meshes/$name.msh"
done
for name in "${with_binary[@]}"; do
  mesh "$name" -bin -o "$meshes/$name-binary.msh"
done
ls -l "$meshes"/*.msh
