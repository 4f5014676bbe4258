#!/bin/sh
# Installs the Debian packages rollroller needs, and only those that are missing.
# Prints nothing when everything is present.  Run as root, or with sudo available.
set -e
PKGS="build-essential pkg-config libbox2d-dev libncurses-dev libreadline-dev
      libcmocka-dev libfmt-dev gnuplot-nox tmux clang libclang-rt-14-dev"
missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "deps: installing missing Debian packages:$missing"
if [ "$(id -u)" -eq 0 ]; then SUDO=""; elif command -v sudo >/dev/null; then SUDO="sudo"; else
    echo "deps: need root (or sudo) to run: apt-get install$missing" >&2; exit 1; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq || echo "deps: apt-get update failed; trying the install anyway" >&2
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing
echo "deps: done"
