#!/bin/sh
# check_deps.sh - tests/deps.sh: silent when all is installed; its lists; as non-root it names the exact apt-get command
set -u
fail() { echo "check_deps: FAIL: $*"; exit 1; }
out=$(sh tests/deps.sh 2>&1) || fail "deps.sh failed on this machine: $out"
[ -z "$out" ] || fail "deps.sh printed something with every package installed: $out"
# the list check_packages.sh reads: the override replaces it; a bad argument is refused
[ "$(BIPED_DEPS_PKGS="make cpio" sh tests/deps.sh --list)" = "make cpio" ] || fail "--list does not follow BIPED_DEPS_PKGS"
sh tests/deps.sh --list | tr ' ' '\n' | grep -qx libnewlib-arm-none-eabi || fail "--list lacks libnewlib-arm-none-eabi"
sh tests/deps.sh --list-fresh | tr ' ' '\n' | grep -qx debootstrap || fail "--list-fresh lacks debootstrap"
err=$(sh tests/deps.sh --bogus 2>&1); rc=$?
[ $rc = 2 ] && echo "$err" | grep -q "unknown argument '--bogus'" || fail "a bad argument: exit $rc, '$err'"

command -v setpriv >/dev/null 2>&1 || { echo "no setpriv: cannot run as non-root"; exit 77; }
[ "$(id -u)" = 0 ] || { echo "not root: cannot switch to an unprivileged user"; exit 77; }
err=$(BIPED_DEPS_PKGS="make biped-no-such-package-a biped-no-such-package-b" \
      setpriv --reuid=65534 --regid=65534 --clear-groups sh tests/deps.sh 2>&1)
rc=$?
[ $rc -ne 0 ] || fail "non-root run with missing packages exited 0"
echo "$err" | grep -q "sudo apt-get install -y --no-install-recommends biped-no-such-package-a biped-no-such-package-b$" \
    || fail "the message does not name the exact apt-get command: $err"
echo "$err" | grep -q "install -y --no-install-recommends make" && fail "an installed package was listed as missing: $err"
echo "check_deps: installed set silent; non-root message: $(echo "$err" | tail -n 1)"
