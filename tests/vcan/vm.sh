#!/bin/sh
# vm.sh - run one command where a real vcan0 exists: natively if the kernel can make one, else in a qemu TCG guest
# SPDX-License-Identifier: MIT
#
# usage: tests/vcan/vm.sh [--native | --vm] [--timeout SECONDS] [--] COMMAND [ARGS...]
#
# Natively (a kernel with CAN, run as root): creates vcan0 if missing and runs COMMAND.
# Otherwise: fetches Debian's stock kernel package with `apt-get download` into a cache
# under $BUILD/vcan/ (unpacked with dpkg-deb -x, never installed), builds a busybox
# initramfs that loads the CAN, virtio and 9p modules, boots it under
# qemu-system-x86_64 -accel tcg with the host's / shared over 9p, brings vcan0 up,
# chroots into the host root and runs COMMAND in the current directory. COMMAND's exit
# status comes back through a file on the shared root; a missing file (guest died,
# timed out) is a failure (exit 124 on timeout, 125 otherwise). Exit 77 = cannot run.
set -u
BUILD=${BUILD:-build}
mode=auto
tmo=240
while [ $# -gt 0 ]; do
    case $1 in
        --native) mode=native; shift ;;
        --vm) mode=vm; shift ;;
        --timeout) tmo=$2; shift 2 ;;
        --help|-h) sed -n '4,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        --) shift; break ;;
        -*) echo "vm.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
        *) break ;;
    esac
done
[ $# -gt 0 ] || { echo "vm.sh: no command given (see --help)" >&2; exit 2; }

native_ok() {
    ip link show vcan0 >/dev/null 2>&1 && return 0
    ip link add dev vcan0 type vcan 2>/dev/null && ip link set up vcan0 2>/dev/null
}

if [ "$mode" != vm ] && native_ok; then
    ip link set up vcan0 2>/dev/null
    exec timeout "$tmo" "$@"
fi
if [ "$mode" = native ]; then
    echo "vm.sh: this kernel cannot create vcan0 ('ip link add dev vcan0 type vcan' failed)" >&2
    exit 77
fi

for tool in qemu-system-x86_64 apt-get dpkg-deb cpio gzip busybox; do
    command -v "$tool" >/dev/null 2>&1 || { echo "vm.sh: '$tool' not found (run make deps)" >&2; exit 77; }
done
[ -x /bin/busybox ] || { echo "vm.sh: /bin/busybox missing (package busybox-static)" >&2; exit 77; }

here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$BUILD/vcan"
cache=$(cd "$BUILD/vcan" && pwd)
sh "$here/fetch-kernel.sh" "$cache" || exit 77
kver=$(cat "$cache/kver")
kroot="$cache/kernel"
initrd="$cache/initramfs-$kver.gz"
if [ ! -s "$initrd" ] || [ "$here/guest-init.sh" -nt "$initrd" ]; then
    sh "$here/mkinitramfs.sh" "$kroot" "$kver" "$here/guest-init.sh" "$initrd" || exit 77
fi

# The run directory carries the command in and its status out.
run=$(mktemp -d "$cache/run.XXXXXX")
{
    echo "cd '$(pwd)' || exit 126"
    printf 'export BUILD=%s PATH=%s\n' "'$BUILD'" "'$PATH'"
    printf 'exec'
    for a in "$@"; do printf " '%s'" "$(printf '%s' "$a" | sed "s/'/'\\\\''/g")"; done
    echo
} >"$run/cmd.sh"

timeout "$tmo" qemu-system-x86_64 -accel tcg -m 1024 -smp 1 -nographic -no-reboot -nodefaults \
    -serial stdio -monitor none \
    -kernel "$kroot/boot/vmlinuz-$kver" -initrd "$initrd" \
    -virtfs local,path=/,mount_tag=hostroot,security_model=passthrough,multidevs=remap,id=hr \
    -append "console=ttyS0 quiet loglevel=3 panic=-1 biped_run=$run" </dev/null
qrc=$?
if [ -f "$run/status" ]; then
    rc=$(cat "$run/status")
else
    echo "vm.sh: the guest left no exit status (qemu exit $qrc$( [ $qrc = 124 ] && echo ', timed out after '"$tmo"' s'))" >&2
    [ $qrc = 124 ] && rc=124 || rc=125
fi
rm -rf "$run"
exit "$rc"
