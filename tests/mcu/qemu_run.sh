#!/bin/sh
# qemu_run.sh - run one MCU image under qemu-system-arm with semihosting on stdout; exit status = the image's
# usage: qemu_run.sh m4f|m3 IMAGE.elf [extra qemu args...]   (env QEMU_TIMEOUT, default 20 s)
set -u
[ $# -ge 2 ] || { echo "usage: qemu_run.sh m4f|m3 IMAGE.elf [qemu args]" >&2; exit 2; }
variant=$1; elf=$2; shift 2
case $variant in
    m4f) machine=netduinoplus2 ;;
    m3)  machine=mps2-an385 ;;
    *) echo "qemu_run.sh: unknown variant '$variant' (m4f or m3)" >&2; exit 2 ;;
esac
[ -f "$elf" ] || { echo "qemu_run.sh: no image '$elf'" >&2; exit 2; }
exec timeout "${QEMU_TIMEOUT:-20}" qemu-system-arm -M "$machine" -display none -monitor none \
    -chardev stdio,id=con,mux=on -serial chardev:con \
    -semihosting-config enable=on,target=native,chardev=con \
    "$@" -kernel "$elf" </dev/null
