#!/bin/sh
# fetch-kernel.sh - download Debian's stock kernel package into a cache and unpack it (never installed)
# SPDX-License-Identifier: MIT
# usage: fetch-kernel.sh CACHE_DIR   -> CACHE_DIR/kernel/{boot,lib/modules}, CACHE_DIR/kver
set -u
cache=${1:?usage: fetch-kernel.sh CACHE_DIR}
mkdir -p "$cache" && cache=$(cd "$cache" && pwd)
if [ -s "$cache/kver" ] && [ -f "$cache/kernel/boot/vmlinuz-$(cat "$cache/kver")" ]; then exit 0; fi
kpkg() { apt-cache depends linux-image-amd64 2>/dev/null | sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*\)$/\1/p' | head -n 1; }
pkg=$(kpkg)
# a root without package lists (a fresh bootstrap, a container image): fetch them, as root
if [ -z "$pkg" ] && [ "$(id -u)" = 0 ]; then
    echo "fetch-kernel: apt has no package lists; apt-get update" >&2
    apt-get update -qq >"$cache/update.log" 2>&1 || { echo "fetch-kernel: apt-get update failed; see $cache/update.log" >&2; exit 1; }
    pkg=$(kpkg)
fi
if [ -z "$pkg" ]; then
    echo "fetch-kernel: apt-cache knows no linux-image-amd64 dependency (run apt-get update as root)" >&2
    exit 1
fi
( cd "$cache" && rm -f ./*.deb && apt-get download -q "$pkg" >"$cache/download.log" 2>&1 ) || {
    echo "fetch-kernel: 'apt-get download $pkg' failed; see $cache/download.log" >&2; exit 1; }
rm -rf "$cache/kernel"
dpkg-deb -x "$cache"/"$pkg"_*.deb "$cache/kernel" || { echo "fetch-kernel: dpkg-deb -x failed" >&2; exit 1; }
kver=$(ls "$cache/kernel/lib/modules" | head -n 1)
[ -f "$cache/kernel/boot/vmlinuz-$kver" ] || { echo "fetch-kernel: no vmlinuz-$kver in $pkg" >&2; exit 1; }
rm -f "$cache"/*.deb
# Keep only the kernel image and the modules the guest loads (the package unpacks to ~400 MB).
here=$(cd "$(dirname "$0")" && pwd)
mods="$cache/kernel/lib/modules/$kver/kernel"
keep="$cache/keep.tmp"
mkdir -p "$keep"
while read -r m; do
    [ -n "$m" ] || continue
    mkdir -p "$keep/$(dirname "$m")"
    mv "$mods/$m" "$keep/$m" 2>/dev/null || mv "$mods/$m.xz" "$keep/$m.xz" 2>/dev/null
done <"$here/modules.txt"
rm -rf "$mods" "$cache/kernel/usr" && mv "$keep" "$mods"
echo "$kver" >"$cache/kver"
echo "fetch-kernel: $pkg unpacked into $cache/kernel"
