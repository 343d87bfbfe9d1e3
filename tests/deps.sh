#!/bin/sh
# deps.sh - install the Debian packages the build and the tests need (only the missing ones, quietly)
set -u
PKGS="make gcc clang libclang-rt-14-dev libcmocka-dev libnlopt-dev gcc-arm-none-eabi binutils-arm-none-eabi
qemu-system-arm qemu-system-x86 can-utils busybox-static cpio iproute2 kmod
gcc-riscv64-unknown-elf binutils-riscv64-unknown-elf qemu-system-misc"
# tests/check_deps.sh replaces the list to exercise the missing-package paths
[ -n "${BIPED_DEPS_PKGS:-}" ] && PKGS=$BIPED_DEPS_PKGS
missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
cmd="apt-get install -y --no-install-recommends$missing"
if [ "$(id -u)" != 0 ]; then
    echo "deps: these Debian packages are missing:$missing" >&2
    echo "deps: install them as root, then run make test again:" >&2
    echo "    sudo apt-get update && sudo $cmd" >&2
    exit 1
fi
echo "deps: installing$missing"
export DEBIAN_FRONTEND=noninteractive
if ! apt-get update -qq >/dev/null 2>&1 || ! apt-get install -y -qq --no-install-recommends $missing >/tmp/biped-deps.log 2>&1; then
    echo "deps: '$cmd' failed; see /tmp/biped-deps.log" >&2
    exit 1
fi
