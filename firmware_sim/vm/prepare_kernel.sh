#!/usr/bin/env bash
# Fetches Debian's own amd64 kernel once into CACHE_DIR (apt-get download of the package that
# linux-image-amd64 depends on; unpacked with dpkg-deb -x because installing would run initramfs
# hooks), runs depmod on its modules and cuts the uncompressed vmlinux (PVH entry for qemu's
# -kernel with qboot) out of the bzImage. Prints the kernel directory on stdout.
#   usage: prepare_kernel.sh CACHE_DIR
set -euo pipefail
cache=${1:?usage: prepare_kernel.sh CACHE_DIR}
mkdir -p "$cache"
cache=$(cd "$cache" && pwd)
pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}')
if [ -z "$pkg" ]; then
  # Offline or no apt lists: reuse whatever kernel the cache already holds.
  pkg=$(ls -1 "$cache" 2>/dev/null | grep '^linux-image-' | sort | tail -1 || true)
  [ -n "$pkg" ] || { echo "prepare_kernel: no linux-image-amd64 in apt (run apt-get update)" >&2; exit 1; }
fi
dir="$cache/$pkg"
if [ -f "$dir/vmlinux" ] && [ -f "$dir/ready" ]; then
  echo "$dir"
  exit 0
fi
rm -rf "$dir" && mkdir -p "$dir/deb"
(cd "$dir/deb" && apt-get download "$pkg" >&2 2>/dev/null || (cd "$dir/deb" && apt-get download "$pkg" >&2))
dpkg-deb -x "$dir"/deb/*.deb "$dir/root"
version=$(ls -1 "$dir/root/lib/modules" | head -1)
depmod -b "$dir/root" "$version"
bzimage="$dir/root/boot/vmlinuz-$version"
# The bzImage carries the kernel compressed; try each xz/gzip/zstd magic until one yields ELF.
found=0
for magic in '\xfd\x37\x7a\x58\x5a\x00' '\x1f\x8b\x08' '\x28\xb5\x2f\xfd'; do
  for off in $(LC_ALL=C grep -obUaP "$magic" "$bzimage" | cut -d: -f1); do
    case "$magic" in
      *x5a*) tool="xz -dc" ;;
      *x8b*) tool="gzip -dc" ;;
      *) tool="zstd -dc" ;;
    esac
    tail -c +$((off + 1)) "$bzimage" | $tool > "$dir/vmlinux.tmp" 2>/dev/null || true
    if [ "$(head -c 4 "$dir/vmlinux.tmp" | od -An -c | tr -d ' ')" = '177ELF' ]; then
      mv "$dir/vmlinux.tmp" "$dir/vmlinux"
      found=1
      break 2
    fi
  done
done
rm -f "$dir/vmlinux.tmp"
[ "$found" = 1 ] || { echo "prepare_kernel: could not extract vmlinux from $bzimage" >&2; exit 1; }
echo "$version" > "$dir/version"
# Keep only what the CAN tests load (the full module tree is ~400 MB).
mods="$dir/root/lib/modules/$version"
find "$mods/kernel" -name '*.ko*' ! -path '*/net/can/*' ! -path '*/drivers/net/can/*' -delete
rm -rf "$dir/deb" "$dir/root/boot" "$dir/root/usr"
touch "$dir/ready"
echo "$dir"
