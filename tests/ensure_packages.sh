#!/usr/bin/env bash
# Installs the Debian packages the full test run needs when any is missing:
# the Cortex-M4F cross toolchain with newlib and libstdc++, QEMU for the
# processor-in-the-loop runs, and rt-tests for cyclictest. Says so in one
# line; never skips silently.
set -euo pipefail
need=()
for pkg in gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm rt-tests; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || need+=("$pkg")
done
if [ ${#need[@]} -eq 0 ]; then
  echo "ensure_packages: cross toolchain, qemu-system-arm and cyclictest present"
  exit 0
fi
echo "ensure_packages: installing ${need[*]} (Debian packages)"
if [ "$(id -u)" -ne 0 ]; then
  echo "ensure_packages: error: need root to apt-get install ${need[*]}" >&2
  exit 2
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >/dev/null
apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
