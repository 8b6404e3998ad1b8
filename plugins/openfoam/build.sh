#!/usr/bin/env bash
# plugins/openfoam/build.sh BUILD_DIR [JOBS]
# Build the project's OpenFOAM solvers (every plugins/openfoam/<name>/ with a Make/ folder)
# with wmake against the runtime's OpenFOAM v1912 tree (OPENFOAM_SRC, default
# /opt/src/openfoam, made by containers/provision.sh: wmake, lnInclude folders, the packaged
# libraries as its library folder) into BUILD_DIR/openfoam/bin/<name>. The sources are copied
# to BUILD_DIR/openfoam/src/<name> with their times kept, so that wmake's objects stay out of
# the checkout and an unchanged source is not recompiled. Called by `make build-inside`.
set -euo pipefail
die() { echo "plugins/openfoam/build.sh: error: $*" >&2; exit 2; }
[ $# -ge 1 ] || die "usage: plugins/openfoam/build.sh BUILD_DIR [JOBS]"
here=$(cd "$(dirname "$0")" && pwd)
jobs=${2:-2}
of=${OPENFOAM_SRC:-/opt/src/openfoam}
[ -f "$of/etc/bashrc" ] && [ -x "$of/platforms/tools/linux64Gcc/wmkdepend" ] \
  || die "no prepared OpenFOAM v1912 source tree at $of (containers/provision.sh makes it in the runtime; set OPENFOAM_SRC)"
mkdir -p "$1/openfoam/src" "$1/openfoam/bin"
build=$(cd "$1" && pwd)
set +eu
. "$of/etc/bashrc" WM_COMPILER_TYPE=system WM_MPLIB=SYSTEMOPENMPI > "$build/openfoam/env.log" 2>&1
set -eu
[ "${WM_OPTIONS:-}" = linux64GccDPInt32Opt ] || die "OpenFOAM environment of $of: WM_OPTIONS=${WM_OPTIONS:-unset} (see $build/openfoam/env.log)"
export FOAM_USER_APPBIN="$build/openfoam/bin"
for app in "$here"/*/; do
  name=$(basename "$app")
  [ -f "$app/Make/files" ] || continue
  dst="$build/openfoam/src/$name"
  mkdir -p "$dst/Make"
  find "$dst" -maxdepth 1 -type f -delete
  cp -p "$app"/*.[CH] "$dst/"
  cp -p "$app/Make/files" "$app/Make/options" "$dst/Make/"
  log="$build/openfoam/$name.log"
  start=$(date +%s)
  if ! (cd "$dst" && wmake -j "$jobs") > "$log" 2>&1; then
    grep -E 'error|Error' "$log" | head -n 20 >&2
    die "wmake of $name failed; see $log"
  fi
  [ -x "$FOAM_USER_APPBIN/$name" ] || die "wmake of $name made no $FOAM_USER_APPBIN/$name; see $log"
  echo "plugins/openfoam: $name -> $FOAM_USER_APPBIN/$name ($(( $(date +%s) - start )) s)"
done
