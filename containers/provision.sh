#!/usr/bin/env bash
# Provision the project runtime inside a Debian 13 (trixie) root, as root.
# The single recipe used by:
#   - containers/Containerfile      (docker/podman build)
#   - containers/apptainer.def      (apptainer build, Bootstrap: debootstrap)
#   - containers/build-root         (debootstrap + bubblewrap, no container engine)
# Inputs, next to this script: packages.txt, requirements.txt, requirements-nodeps.txt,
# sources.sha256.
# Result: Debian packages of packages.txt; YADE, LIGGGHTS and OpenFOAM sources of the
# installed versions in /opt/src (checksum-verified against sources.sha256); OpenFOAM's
# wmake and lnInclude folders built in /opt/src/openfoam, against the packaged libraries
# (the project's solver plugins/openfoam/DPMFoamLayered compiles there: make build-inside);
# venv in /opt/venv; /etc/immersed-runtime with what was installed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
die() { echo "provision: error: $*" >&2; exit 1; }
[ "$(id -u)" = 0 ] || die "must run as root inside the runtime root"
grep -q 'VERSION_CODENAME=trixie' /etc/os-release || die "this is not Debian 13 (trixie): $(grep PRETTY_NAME /etc/os-release)"
export DEBIAN_FRONTEND=noninteractive LC_ALL=C.UTF-8

# Mirror: from the root's own apt sources (written by debootstrap or the base image).
mirror=${MIRROR:-$(grep -hoE '(https?|file)://[^ ]+' /etc/apt/sources.list /etc/apt/sources.list.d/* 2>/dev/null | grep -v security | head -n1 || true)}
[ -n "$mirror" ] || die "no Debian mirror found in /etc/apt/sources.list*; set MIRROR"


pkgs=$(sed -e 's/#.*//' "$here/packages.txt" | tr -s ' \n' ' ')
apt-get update -q || die "apt-get update failed (no network to the package mirror $mirror?)"
apt-get install -y -q --no-install-recommends $pkgs || die "apt-get install failed"
apt-get clean

# Sources of the exact installed YADE, LIGGGHTS and OpenFOAM versions (headers for plugins).
mkdir -p /opt/src && cd /opt/src
# Only the upstream tarballs are served from the pool, so fetch them directly and
# verify them against sources.sha256 (the checksums of Debian's Sources index).
for src in yade liggghts openfoam; do
  ver=$(dpkg-query -W -f='${source:Version}' "$src"); up=${ver#*:}; up=${up%-*}
  ext=$(awk -v p="${src}_${up}.orig.tar." 'index($2,p)==1 {print substr($2,length(p)+1)}' "$here/sources.sha256")
  [ -n "$ext" ] || die "no checksum for ${src}_${up}.orig.tar.* in containers/sources.sha256 (installed $src $ver)"
  f="${src}_${up}.orig.tar.$ext"
  url="${mirror%/}/pool/main/${src:0:1}/$src/$f"
  python3 -c 'import sys, urllib.request; urllib.request.urlretrieve(sys.argv[1], sys.argv[2])' "$url" "$f" \
    || die "could not download $url"
done
for f in *.orig.tar.*; do
  want=$(awk -v f="$f" '$2==f {print $1}' "$here/sources.sha256")
  [ -n "$want" ] || die "no checksum for $f in containers/sources.sha256 (sha256: $(sha256sum "$f" | cut -d' ' -f1))"
  echo "$want  $f" | sha256sum -c --quiet - || die "checksum mismatch for $f"
done
rm -rf yade liggghts
mkdir yade liggghts
tar -xf yade_*.orig.tar.* -C yade --strip-components=1
tar -xf liggghts_*.orig.tar.* -C liggghts --strip-components=1
[ -f yade/core/Omega.hpp ] || die "unexpected YADE source layout"
[ -f liggghts/src/modify.cpp ] || die "unexpected LIGGGHTS source layout"
# OpenFOAM v1912: the parts a solver derived from DPMFoam compiles against (wmake, etc/,
# src/, the lagrangian solvers), not the rest of the tree (utilities, tutorials, doc).
rm -rf openfoam && mkdir openfoam
oftar=$(ls openfoam_*.orig.tar.*)
oftop=$(tar -tf "$oftar" | head -n1 | cut -d/ -f1) || true
[ -n "$oftop" ] || die "cannot list $oftar"
tar -xf "$oftar" -C openfoam --strip-components=1 "$oftop/META-INFO" "$oftop/COPYING" "$oftop/bin" "$oftop/etc" \
    "$oftop/wmake" "$oftop/src" "$oftop/applications/solvers/lagrangian" || die "could not unpack $oftar"
[ -f openfoam/applications/solvers/lagrangian/DPMFoam/DPMFoam.C ] && [ -f openfoam/wmake/wmake ] \
    || die "unexpected OpenFOAM source layout"
rm -f ./*.orig.tar.*
# wmake (its two helper programs) and the lnInclude folders, in the tree's own environment
# (etc/bashrc: linux64GccDPInt32Opt with the system compiler and MPI, as Debian's build);
# the tree's library folder is the packaged libraries' /usr/lib.
(
  set +eu
  . /opt/src/openfoam/etc/bashrc WM_COMPILER_TYPE=system WM_MPLIB=SYSTEMOPENMPI > /opt/src/openfoam-env.log 2>&1
  set -e
  [ "$WM_PROJECT_DIR" = /opt/src/openfoam ] && [ "$WM_OPTIONS" = linux64GccDPInt32Opt ] \
    || { echo "provision: error: OpenFOAM environment: WM_PROJECT_DIR=$WM_PROJECT_DIR WM_OPTIONS=$WM_OPTIONS" >&2; exit 1; }
  mkdir -p "$WM_PROJECT_DIR/platforms/$WM_OPTIONS"
  ln -sfn /usr/lib "$FOAM_LIBBIN"
  make -C "$WM_DIR/src" > /opt/src/openfoam-wmake.log 2>&1
  wmakeLnIncludeAll "$FOAM_SRC" "$FOAM_SOLVERS/lagrangian" >> /opt/src/openfoam-wmake.log 2>&1
  # header-only folders without a Make/ (DPMFoam includes them)
  for d in TurbulenceModels/phaseIncompressible TurbulenceModels/phaseCompressible; do
    wmakeLnInclude -u "$FOAM_SRC/$d" >> /opt/src/openfoam-wmake.log 2>&1
  done
  [ -x "$WM_PROJECT_DIR/platforms/tools/linux64Gcc/wmkdepend" ] \
    && [ -e "$FOAM_SRC/TurbulenceModels/phaseIncompressible/lnInclude/PhaseIncompressibleTurbulenceModel.H" ] \
    && [ -e "$FOAM_SRC/lagrangian/intermediate/lnInclude/KinematicCloud.H" ]
) || die "building OpenFOAM's wmake and lnInclude folders failed; see /opt/src/openfoam-wmake.log"

# Python environment.
python3 -m venv --system-site-packages /opt/venv
npv=$(python3 -c 'import numpy; print(numpy.__version__)')
echo "numpy==$npv" > /opt/venv/constraints.txt
/opt/venv/bin/pip install -q --no-cache-dir -r "$here/requirements.txt" -c /opt/venv/constraints.txt \
  || die "pip install of containers/requirements.txt failed"
/opt/venv/bin/pip install -q --no-cache-dir --no-deps -r "$here/requirements-nodeps.txt" \
  || die "pip install of containers/requirements-nodeps.txt failed"

# The folder YADE loads project plugins from (containers/run binds build/yade here).
mkdir -p /usr/lib/x86_64-linux-gnu/yade-double/immersed

{
  echo "yade $(dpkg-query -W -f='${Version}' yade)"
  echo "liggghts $(dpkg-query -W -f='${Version}' liggghts)"
  echo "openfoam $(dpkg-query -W -f='${Version}' openfoam)"
  echo "openfoam-source /opt/src/openfoam (wmake, lnInclude: linux64GccDPInt32Opt)"
  echo "python $(python3 -V 2>&1)"
  /opt/venv/bin/pip freeze
} > /etc/immersed-runtime
echo "provision: done"
