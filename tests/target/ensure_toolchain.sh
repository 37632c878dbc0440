#!/usr/bin/env bash
# Makes sure the cross toolchain and QEMU are installed (Debian packages),
# installing the missing ones with apt-get. Prints exactly one line.
set -euo pipefail

packages=(gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "ensure_toolchain: present: $(arm-none-eabi-gcc -dumpversion) arm-none-eabi-gcc, $(qemu-system-arm --version | head -n1 | awk '{print $4}') qemu-system-arm"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "ensure_toolchain: installing ${missing[*]} with apt-get"
export DEBIAN_FRONTEND=noninteractive
if ! { "${sudo_cmd[@]}" apt-get update -qq && \
       "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >/tmp/ensure_toolchain.log 2>&1; then
  echo "ensure_toolchain: apt-get failed, see /tmp/ensure_toolchain.log" >&2
  exit 1
fi
