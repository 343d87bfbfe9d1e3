#!/bin/busybox sh
# guest-init.sh - /init of the vcan test guest: modules, vcan0, host root over 9p, run the command, power off
# SPDX-License-Identifier: MIT
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for m in $(cat /mods/order); do
    insmod "/mods/$m" || echo "guest: insmod $m failed"
done
ip link set up lo
# candump (can-utils 2020.11) sizes its buffer with SO_RCVBUF, capped by rmem_max: raised so
# that `candump -r 134217728` (tests/vcan/lib.sh) gets 256 MiB, room for every frame of a
# 20-step walk (~72000) even if candump read none of them until the end: no capture drops
echo 268435456 > /proc/sys/net/core/rmem_max
ip link add dev vcan0 type vcan && ip link set up vcan0 || echo "guest: could not create vcan0"
run=$(sed -n 's/.*biped_run=\([^ ]*\).*/\1/p' /proc/cmdline)
if mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144,cache=loose hostroot /host; then
    mount --bind /proc /host/proc
    mount --bind /sys /host/sys
    mount --bind /dev /host/dev
    mount -t tmpfs tmp /host/dev/shm 2>/dev/null
    chroot /host /bin/sh "$run/cmd.sh"
    echo $? >/host"$run/status.part" && mv /host"$run/status.part" /host"$run/status"
    sync
else
    echo "guest: mounting the host root over 9p failed"
fi
poweroff -f
