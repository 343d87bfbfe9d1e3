#!/bin/sh
# mkinitramfs.sh - a busybox initramfs that loads the CAN, virtio and 9p modules and runs guest-init.sh as /init
# SPDX-License-Identifier: MIT
# usage: mkinitramfs.sh KERNEL_ROOT KVER INIT_SCRIPT OUT.gz
set -u
kroot=$1; kver=$2; init=$3; out=$4
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d "${out%.gz}.tmp.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/bin" "$tmp/mods" "$tmp/proc" "$tmp/sys" "$tmp/dev" "$tmp/host"
cp /bin/busybox "$tmp/bin/busybox"
n=0
while read -r m; do
    [ -n "$m" ] || continue
    f="$kroot/lib/modules/$kver/kernel/$m"
    if [ -f "$f" ]; then cp "$f" "$tmp/mods/"
    elif [ -f "$f.xz" ]; then xz -dc "$f.xz" >"$tmp/mods/$(basename "$m")"
    else echo "mkinitramfs: module $m missing in $kroot" >&2; exit 1; fi
    n=$((n + 1))
    echo "$(basename "$m")" >>"$tmp/mods/order"
done <"$here/modules.txt"
cp "$init" "$tmp/init"
chmod +x "$tmp/init"
( cd "$tmp" && find . | cpio -o -H newc --quiet | gzip -1 ) >"$out.part" && mv "$out.part" "$out" || {
    echo "mkinitramfs: cpio/gzip failed" >&2; exit 1; }
echo "mkinitramfs: $out ($n modules)"
