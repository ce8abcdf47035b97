#!/usr/bin/env bash
# The `vcan` ctest: boots Debian's own kernel once under qemu (software emulation, PVH entry
# through qboot), runs guest_tests.sh with the given programs on a real vcan0, and returns the
# guest's status, read from a console line tagged with a random marker.
#   usage: run_vm_tests.sh WORK_DIR CACHE_DIR PROGRAM...
# Exit 77 (ctest: skipped) only when qemu is missing.
set -euo pipefail
work=${1:?usage: run_vm_tests.sh WORK_DIR CACHE_DIR PROGRAM...}
cache=${2:?}
shift 2
here=$(cd "$(dirname "$0")" && pwd)
qemu=$(command -v qemu-system-x86_64 || true)
if [ -z "$qemu" ] || [ ! -f /usr/share/qemu/qboot.rom ]; then
  echo "SKIP: qemu-system-x86_64 or qboot.rom missing (install qemu-system-x86; scripts/setup does)"
  exit 77
fi
mkdir -p "$work"
start=$(date +%s.%N)
kdir=$("$here/prepare_kernel.sh" "$cache")
"$here/build_initramfs.sh" "$kdir" "$work/initramfs.cpio.gz" "$@"
prepared=$(date +%s.%N)
marker=$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')
# no_timer_check: at boot the kernel checks that timer interrupts arrive within a few loops of
# the emulated CPU; on a busy host the emulated guest is too slow for it and the kernel panics
# ("IO-APIC + timer doesn't work"). The check tests the (virtual) hardware, not our programs.
set +e
timeout 300 "$qemu" -kernel "$kdir/vmlinux" -initrd "$work/initramfs.cpio.gz" \
  -bios /usr/share/qemu/qboot.rom -nographic -nodefaults -serial stdio -monitor none \
  -m 256M -no-reboot -append "console=ttyS0 quiet panic=-1 no_timer_check bmds.marker=$marker" \
  < /dev/null 2>&1 | tee "$work/console.log"
set -e
end=$(date +%s.%N)
status=$(sed -n "s/.*BMDS-VM-STATUS-$marker \([0-9]*\).*/\1/p" "$work/console.log" | tail -1)
awk -v a="$start" -v b="$prepared" -v c="$end" \
  'BEGIN { printf "vm: prepare %.1f s, boot + tests %.1f s\n", b - a, c - b }'
if [ -z "$status" ]; then
  echo "vm: FAIL: no status line with the marker (guest crashed or timed out)"
  exit 1
fi
echo "vm: guest status $status"
exit "$status"
