#!/usr/bin/env bash
# Provision the project runtime inside a Debian 13 (trixie) root, as root.
# The single recipe used by:
#   - containers/Containerfile      (docker/podman build)
#   - containers/apptainer.def      (apptainer build, Bootstrap: debootstrap)
#   - containers/build-root         (debootstrap + bubblewrap, no container engine)
# Inputs, next to this script: packages.txt, requirements.txt, requirements-nodeps.txt,
# sources.sha256.
# Result: Debian packages of packages.txt; YADE and LIGGGHTS sources of the installed
# versions in /opt/src (checksum-verified against sources.sha256); venv in /opt/venv;
# /etc/immersed-runtime with what was installed.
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

# Sources of the exact installed YADE and LIGGGHTS versions (headers for plugins).
mkdir -p /opt/src && cd /opt/src
# Only the upstream tarballs are served from the pool, so fetch them directly and
# verify them against sources.sha256 (the checksums of Debian's Sources index).
for src in yade liggghts; do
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
rm -f ./*.orig.tar.*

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
  echo "python $(python3 -V 2>&1)"
  /opt/venv/bin/pip freeze
} > /etc/immersed-runtime
echo "provision: done"
