#!/usr/bin/env bash
# HARDSPHERE bootstrap: installs the Debian packages the project needs and builds LAMMPS 4Feb2025
# (PLUGIN, GRANULAR, KSPACE, MPI, FFTW3, PNG; shared library with RUNPATH) from Debian 13's source
# package into a versioned cache prefix outside the clone. Later runs find the finished prefix and
# return at once. Prints the prefix on its last line ("LAMMPS_PREFIX=...").
#
# Environment:
#   HARDSPHERE_CACHE   cache root (default: $HOME/.cache/hardsphere)
#   HARDSPHERE_NO_APT  set to 1 to skip package installation (you manage packages yourself)
#   HARDSPHERE_JOBS    parallel build jobs (default: nproc)
set -euo pipefail

LAMMPS_VERSION=20250204
DEB_VERSION=20250204+dfsg.1-2
ORIG=lammps_20250204+dfsg.1.orig.tar.xz
# Bump when the LAMMPS build configuration below changes, so that a new prefix is built.
CONFIG_REV=r1

CACHE=${HARDSPHERE_CACHE:-${HOME:-/root}/.cache/hardsphere}
ROOT=$CACHE/lammps-$LAMMPS_VERSION-$CONFIG_REV
PREFIX=$ROOT/prefix
SRC=$ROOT/lammps
STAMP=$PREFIX/.hardsphere-complete
JOBS=${HARDSPHERE_JOBS:-$(nproc)}

log() { echo "[bootstrap] $*" >&2; }

PACKAGES=(build-essential cmake pkg-config libopenmpi-dev openmpi-bin libfftw3-dev libgtest-dev
  libpng-dev zlib1g-dev xz-utils dpkg-dev ca-certificates python3-numpy python3-matplotlib)

need_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep "install ok installed" >/dev/null || missing+=("$p")
  done
  echo "${missing[@]:-}"
}

if [ "${HARDSPHERE_NO_APT:-0}" != 1 ]; then
  missing=$(need_packages)
  if [ -n "$missing" ]; then
    [ "$(id -u)" = 0 ] || { log "missing packages: $missing (run as root or install them)"; exit 1; }
    log "installing: $missing"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q >&2
    # shellcheck disable=SC2086
    apt-get install -y -q --no-install-recommends $missing >&2
  fi
fi

# The LAMMPS Python module (python/lammps of the source, pure Python) into the prefix, with a
# link to the prefix's liblammps.so beside it (the module loads the library next to itself
# first, so Debian 12's old liblammps is never picked up):
#   PYTHONPATH=$PREFIX/lib/python3/site-packages /usr/bin/python3 -c 'import lammps'
PYDIR=$PREFIX/lib/python3/site-packages
install_python_module() {
  [ -f "$PYDIR/lammps/core.py" ] && [ -e "$PYDIR/lammps/liblammps.so" ] && return 0
  [ -f "$SRC/python/lammps/core.py" ] || { log "no python/lammps in $SRC"; return 1; }
  log "installing the LAMMPS Python module into $PYDIR"
  mkdir -p "$PYDIR"
  rm -rf "$PYDIR/lammps"
  cp -r "$SRC/python/lammps" "$PYDIR/lammps"
  ln -sf "$PREFIX/lib/liblammps.so" "$PYDIR/lammps/liblammps.so"
}

if [ -f "$STAMP" ]; then
  install_python_module
  log "LAMMPS $LAMMPS_VERSION found in $PREFIX"
  echo "LAMMPS_PREFIX=$PREFIX"
  echo "LAMMPS_SOURCE_DIR=$SRC/src"
  exit 0
fi

mkdir -p "$ROOT"
DL=$ROOT/download
mkdir -p "$DL"

fetch_source() {
  # Debian 13 (trixie) source package. The mirror may answer 404 for the .dsc while the orig
  # tarball arrives: take the tarball and check it against the SHA-256 that apt-cache lists.
  local list=/etc/apt/sources.list.d/hardsphere-trixie-src.sources
  if ! apt-cache showsrc lammps 2>/dev/null | grep "^Version: $DEB_VERSION" >/dev/null; then
    [ "$(id -u)" = 0 ] || { log "need root to add the trixie deb-src entry"; exit 1; }
    log "adding deb-src entry for trixie ($list)"
    cat > "$list" <<SRC
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: trixie
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
    apt-get update -q >&2
  fi
  local sha
  sha=$(apt-cache showsrc lammps | awk -v f="$ORIG" -v v="$DEB_VERSION" '
    /^Package:/ {ok=0} /^Version:/ {ok=($2==v)}
    /^Checksums-Sha256:/ {s=1; next} /^[^ ]/ {s=0} ok && s && $3==f {print $1; exit}')
  [ -n "$sha" ] || { log "no SHA-256 for $ORIG in apt-cache showsrc"; exit 1; }
  local try
  for try in 1 2 3 4 5; do
    if [ -f "$DL/$ORIG" ] && echo "$sha  $DL/$ORIG" | sha256sum -c --status; then
      log "source tarball verified (sha256 $sha)"
      return 0
    fi
    rm -f "$DL/$ORIG"
    log "fetching lammps=$DEB_VERSION source (try $try)"
    (cd "$DL" && apt-get source --download-only "lammps=$DEB_VERSION" >&2) || true
    sleep $((try * 2))
  done
  log "could not obtain a verified $ORIG"
  exit 1
}

fetch_source
if [ ! -f "$SRC/cmake/CMakeLists.txt" ]; then
  log "unpacking"
  rm -rf "$SRC" "$ROOT/unpack"
  mkdir -p "$ROOT/unpack"
  tar -xJf "$DL/$ORIG" -C "$ROOT/unpack"
  mv "$ROOT/unpack"/* "$SRC"
  rmdir "$ROOT/unpack"
fi

BUILD=$ROOT/build
log "configuring LAMMPS in $BUILD"
cmake -S "$SRC/cmake" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX="$PREFIX" -DCMAKE_INSTALL_LIBDIR=lib \
  -DCMAKE_INSTALL_RPATH="$PREFIX/lib" -DCMAKE_INSTALL_RPATH_USE_LINK_PATH=ON \
  -DCMAKE_EXE_LINKER_FLAGS="-Wl,--enable-new-dtags" -DCMAKE_SHARED_LINKER_FLAGS="-Wl,--enable-new-dtags" \
  -DBUILD_SHARED_LIBS=ON -DBUILD_MPI=ON -DBUILD_OMP=OFF -DLAMMPS_SIZES=smallbig \
  -DPKG_PLUGIN=ON -DPKG_GRANULAR=ON -DPKG_KSPACE=ON -DFFT=FFTW3 -DWITH_PNG=ON -DWITH_JPEG=OFF \
  -DWITH_FFMPEG=OFF -DWITH_GZIP=ON -DBUILD_TOOLS=OFF -DBUILD_LAMMPS_SHELL=OFF -DBUILD_DOC=OFF \
  -DENABLE_TESTING=OFF >&2
log "building LAMMPS with $JOBS jobs (about 6 minutes on 2 cores)"
cmake --build "$BUILD" -j "$JOBS" >&2
cmake --install "$BUILD" >&2
# (grep without -q reads all of its input: with -q it may stop early, lmp then dies of SIGPIPE
# and pipefail fails the check although PLUGIN is there)
"$PREFIX/bin/lmp" -h | grep "PLUGIN" >/dev/null || { log "installed lmp lacks PLUGIN"; exit 1; }
rm -rf "$BUILD" "$DL"
install_python_module
touch "$STAMP"
log "LAMMPS $LAMMPS_VERSION installed in $PREFIX"
echo "LAMMPS_PREFIX=$PREFIX"
echo "LAMMPS_SOURCE_DIR=$SRC/src"
