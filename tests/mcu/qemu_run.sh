#!/bin/sh
# qemu_run.sh - run one MCU image under QEMU (qemu-system-arm, or qemu-system-riscv32 for rv32) with semihosting on stdout; exit status = the image's
# usage: qemu_run.sh m4f|m3|rv32 IMAGE.elf [extra qemu args...]   (env QEMU_TIMEOUT, default 20 s)
set -u
[ $# -ge 2 ] || { echo "usage: qemu_run.sh m4f|m3|rv32 IMAGE.elf [qemu args]" >&2; exit 2; }
variant=$1; elf=$2; shift 2
case $variant in
    m4f)  qemu=qemu-system-arm; machine=netduinoplus2 ;;
    m3)   qemu=qemu-system-arm; machine=mps2-an385 ;;
    # virt: -bios none, so no OpenSBI; the hart starts at 0x80000000 (linker/virt_rv32.ld)
    rv32) qemu=qemu-system-riscv32; machine=virt; set -- -bios none "$@" ;;
    *) echo "qemu_run.sh: unknown variant '$variant' (m4f, m3 or rv32)" >&2; exit 2 ;;
esac
[ -f "$elf" ] || { echo "qemu_run.sh: no image '$elf'" >&2; exit 2; }
exec timeout "${QEMU_TIMEOUT:-20}" "$qemu" -M "$machine" -display none -monitor none \
    -chardev stdio,id=con,mux=on -serial chardev:con \
    -semihosting-config enable=on,target=native,chardev=con \
    "$@" -kernel "$elf" </dev/null
