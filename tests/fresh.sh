#!/bin/sh
# fresh.sh - `make test-fresh`: the README's two commands on a fresh minimal Debian 12 root (debootstrap + chroot)
# SPDX-License-Identifier: MIT
#
# Bootstraps `debootstrap --variant=minbase bookworm` into $BUILD/fresh/root (the mirror this
# machine's apt uses), installs only build-essential and git in it (no recommends), clones the
# repository's committed HEAD there with that git and runs `make test && make run` as root in a
# chroot (proc, sys and dev mounted; the vcan test's QEMU guest runs under TCG). Prints the time
# of each phase; exit status = that of `make test && make run`. Needs root and the network.
# Uncommitted changes are not tested (the clone is of HEAD). The downloaded .debs are kept in
# $BUILD/fresh/cache for the next bootstrap; the root itself is rebuilt every run.
set -u
BUILD=${BUILD:-build}
die() { echo "fresh: $*" >&2; exit 1; }
[ "$(id -u)" = 0 ] || die "needs root (debootstrap and chroot); run 'sudo make test-fresh'"
git rev-parse --verify -q HEAD >/dev/null || die "not in a git checkout with a commit"
sh tests/deps.sh --fresh || die "could not install $(sh tests/deps.sh --list-fresh)"
command -v debootstrap >/dev/null 2>&1 || die "debootstrap not found after 'tests/deps.sh --fresh'"

mkdir -p "$BUILD/fresh/cache" && base=$(cd "$BUILD/fresh" && pwd) || die "cannot create $BUILD/fresh"
root=$base/root
log=$base/fresh.log

# the mirror this machine's apt uses for bookworm (deb822 .sources or one-line sources.list)
mirror_of() { # $1 suite; prints the first URI that serves it
    for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
        [ -f "$f" ] && awk -v s="$1" '$1 == "deb" { for (i = 2; i < NF; i++) if ($i !~ /^\[/ && $i ~ /:\/\//) { if ($(i+1) == s) { print $i; exit } ; break } }' "$f"
    done
    for f in /etc/apt/sources.list.d/*.sources; do
        [ -f "$f" ] && awk -v s="$1" 'BEGIN { RS = ""; FS = "\n" }
            { u = ""; ok = 0
              for (i = 1; i <= NF; i++) { if ($i ~ /^URIs:/) { split($i, w, " "); u = w[2] }
                                          if ($i ~ /^Suites:/) { n = split($i, w, " "); for (j = 2; j <= n; j++) if (w[j] == s) ok = 1 } }
              if (ok && u != "") { print u; exit } }' "$f"
    done
}
mirror=${BIPED_FRESH_MIRROR:-$(mirror_of bookworm | head -n 1)}
mirror=${mirror:-http://deb.debian.org/debian}
security=${BIPED_FRESH_SECURITY:-$(mirror_of bookworm-security | head -n 1)}
security=${security:-http://deb.debian.org/debian-security}

mounted=""
# the processes still running inside the root (by their pid), then the mounts, innermost first
cleanup() {
    for p in /proc/[0-9]*; do
        [ "$(readlink "$p/root" 2>/dev/null)" = "$root" ] && kill -9 "${p#/proc/}" 2>/dev/null
    done
    for m in $mounted; do umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || echo "fresh: could not unmount $m" >&2; done
    mounted=""
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP
mounts_under() { awk -v r="$1" '$2 == r || index($2, r "/") == 1 { print $2 }' /proc/mounts | sort -r; }
for m in $(mounts_under "$root"); do umount "$m" 2>/dev/null || umount -l "$m" || die "cannot unmount $m (left by an earlier run)"; done
[ -z "$(mounts_under "$root")" ] || die "something is still mounted under $root"
rm -rf --one-file-system "$root" || die "cannot remove the old $root"

t0=$(date +%s)
echo "fresh: debootstrap --variant=minbase bookworm from $mirror into $root (log: $log)"
debootstrap --variant=minbase --cache-dir="$base/cache" --keyring=/usr/share/keyrings/debian-archive-keyring.gpg \
    bookworm "$root" "$mirror" >"$log" 2>&1 || { tail -n 20 "$log" >&2; die "debootstrap failed (log: $log)"; }
t1=$(date +%s)
cat >"$root/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb $security bookworm-security main
EOF
cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null
# a chroot is no booted system: no package may start a daemon in it
printf '#!/bin/sh\nexit 101\n' >"$root/usr/sbin/policy-rc.d" && chmod +x "$root/usr/sbin/policy-rc.d"
mount -t proc proc "$root/proc" && mounted="$root/proc $mounted" || die "cannot mount proc"
mount -t sysfs sys "$root/sys" && mounted="$root/sys $mounted" || die "cannot mount sysfs"
mount --bind /dev "$root/dev" && mounted="$root/dev $mounted" || die "cannot bind /dev"
mount --bind /dev/pts "$root/dev/pts" && mounted="$root/dev/pts $mounted" || die "cannot bind /dev/pts"
mount -t tmpfs shm "$root/dev/shm" && mounted="$root/dev/shm $mounted" || die "cannot mount a tmpfs on dev/shm"

# run a command line in the root as a fresh root login would (clean environment)
in_root() {
    chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb DEBIAN_FRONTEND=noninteractive \
        PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin /bin/sh -c "$1"
}
echo "fresh: apt-get install build-essential git (no recommends)"
in_root 'apt-get update -qq && apt-get install -y -qq --no-install-recommends build-essential git' >>"$log" 2>&1 ||
    { tail -n 20 "$log" >&2; die "installing build-essential and git in the root failed (log: $log)"; }
git bundle create "$root/root/src.bundle" HEAD >>"$log" 2>&1 || die "git bundle of HEAD failed"
rev=$(git rev-parse --short HEAD)
in_root 'cd /root && git -c advice.detachedHead=false clone -q src.bundle biped && rm src.bundle' >>"$log" 2>&1 ||
    die "git clone in the root failed (log: $log)"
t2=$(date +%s)

echo "fresh: make test (clone of $rev; output in $log)"
in_root 'cd /root/biped && make test' >>"$log" 2>&1; rc_test=$?
t3=$(date +%s)
grep '^tests: ' "$log" | tail -n 1 | sed 's/^/fresh: make test: /'
grep -E '^(FAIL|SKIP) ' "$log" | sed 's/^/fresh:   /'
rc_run=1
if [ $rc_test = 0 ]; then
    echo "fresh: make run"
    in_root 'cd /root/biped && make run' >>"$log" 2>&1; rc_run=$?
    grep '^summary: [0-9]* steps' "$log" | tail -n 1 | sed 's/^/fresh: make run: /'
fi
t4=$(date +%s)
echo "fresh: bootstrap $((t1 - t0)) s, build-essential + git + clone $((t2 - t1)) s, make test $((t3 - t2)) s (exit $rc_test), make run $((t4 - t3)) s (exit $rc_run); total $((t4 - t0)) s"
[ $rc_test = 0 ] && [ $rc_run = 0 ] || die "FAIL: make test && make run in a fresh Debian 12 root (log: $log)"
echo "fresh: PASS: make test && make run in a fresh Debian 12 root"
