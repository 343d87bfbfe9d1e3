#!/bin/sh
# deps.sh - install the Debian packages the build and the tests need (only the missing ones, quietly)
# usage: deps.sh            install what `make test` needs
#        deps.sh --fresh    install what `make test-fresh` needs besides (tests/fresh.sh)
#        deps.sh --list | --list-fresh    print the list (tests/check_packages.sh reads it)
# Every file `make test` uses from outside the repository belongs to a package in PKGS, to their
# dependency closure, or to build-essential, git and Debian's required set: tests/check_packages.sh.
set -u
PKGS="make gcc clang libclang-rt-14-dev libcmocka-dev libnlopt-dev cppcheck clang-tidy gcovr
gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi
gcc-riscv64-unknown-elf binutils-riscv64-unknown-elf
qemu-system-arm qemu-system-x86 qemu-system-misc can-utils busybox-static cpio iproute2 kmod
libxml2-utils"
FRESH_PKGS="debootstrap debian-archive-keyring"
# tests/check_deps.sh and tests/check_packages.sh replace the list to exercise the missing-package paths
[ -n "${BIPED_DEPS_PKGS:-}" ] && PKGS=$BIPED_DEPS_PKGS
case ${1:-} in
    "") ;;
    --fresh) PKGS=$FRESH_PKGS ;;
    --list) echo $PKGS; exit 0 ;;
    --list-fresh) echo $FRESH_PKGS; exit 0 ;;
    *) echo "deps: unknown argument '$1' (accepted: none, --fresh, --list, --list-fresh)" >&2; exit 2 ;;
esac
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
log=${TMPDIR:-/tmp}/biped-deps.log
if ! apt-get update -qq >"$log" 2>&1 || ! apt-get install -y -qq --no-install-recommends $missing >>"$log" 2>&1; then
    echo "deps: 'apt-get update && $cmd' failed; see $log" >&2
    exit 1
fi
