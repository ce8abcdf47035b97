#!/usr/bin/env bash
# Builds the guest's initramfs: busybox-static, Debian's CAN modules (can, can-raw, can-dev,
# vcan, in modules.dep order), candump and cansend (+ their shared libraries), the given test programs and
# guest_tests.sh as the workload of /init.
#   usage: build_initramfs.sh KERNEL_DIR OUT.cpio.gz PROGRAM...
set -euo pipefail
kdir=${1:?usage: build_initramfs.sh KERNEL_DIR OUT.cpio.gz PROGRAM...}
out=${2:?}
shift 2
here=$(cd "$(dirname "$0")" && pwd)
version=$(cat "$kdir/version")
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
mkdir -p "$stage"/{bin,dev,proc,sys,tmp,lib/modules}
cp /bin/busybox "$stage/bin/busybox"
! ldd "$stage/bin/busybox" > /dev/null 2>&1 ||
  { echo "build_initramfs: /bin/busybox is not static (install busybox-static)" >&2; exit 1; }

# Modules with their dependencies first (modules.dep lists them, nearest last).
mods="$kdir/root/lib/modules/$version"
: > "$stage/modules.list"
add_module() {
  local rel=$1 line deps d
  line=$(grep "^${rel}:" "$mods/modules.dep") || { echo "build_initramfs: $rel not in modules.dep" >&2; exit 1; }
  deps=${line#*:}
  for d in $(echo $deps | tr ' ' '\n' | tac); do
    grep -qx "$d" "$stage/modules.list" || add_module "$d"
  done
  grep -qx "$rel" "$stage/modules.list" || {
    echo "$rel" >> "$stage/modules.list"
    mkdir -p "$stage/lib/modules/$(dirname "$rel")"
    cp "$mods/$rel" "$stage/lib/modules/$rel"
  }
}
for m in can can-raw vcan; do
  rel=$(grep -o "^[^:]*/${m}\.ko[^:]*" "$mods/modules.dep" | head -1)
  [ -n "$rel" ] || { echo "build_initramfs: module $m not found for $version" >&2; exit 1; }
  add_module "$rel"
done

# Programs: static ones as they are, dynamic ones with their libraries.
copy_program() {
  local prog=$1
  cp "$prog" "$stage/bin/"
  if ldd "$prog" > /dev/null 2>&1; then  # dynamic: bring its libraries
    for lib in $(ldd "$prog" | grep -o '/[^ ]*'); do
      mkdir -p "$stage$(dirname "$lib")"
      cp -L "$lib" "$stage$lib"
    done
  fi
}
for prog in "$@"; do copy_program "$prog"; done
copy_program "$(command -v candump)"
copy_program "$(command -v cansend)"

cp "$here/guest_tests.sh" "$stage/guest_tests.sh"
cat > "$stage/init" <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mount -t tmpfs tmp /tmp
marker=$(sed -n 's/.*bmds\.marker=\([A-Za-z0-9]*\).*/\1/p' /proc/cmdline)
sh /guest_tests.sh
status=$?
echo "BMDS-VM-STATUS-$marker $status"
poweroff -f
INIT
chmod +x "$stage/init" "$stage/guest_tests.sh"
(cd "$stage" && find . | LC_ALL=C sort | cpio -o -H newc --quiet | gzip -1) > "$out.tmp"
mv "$out.tmp" "$out"
