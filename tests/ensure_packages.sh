#!/usr/bin/env bash
# Installs the Debian packages the tests need when any is missing: the
# Cortex-M4F cross toolchain with newlib and libstdc++, QEMU for the
# processor-in-the-loop runs, and rt-tests for cyclictest. Used by
# tests/run_all.sh and by the target tests' fixture (tests/target/
# build_images.sh). Says what it did in one line; never skips silently.
# Not root: uses password-less sudo (sudo -n) if there is one, else exits 2.
set -euo pipefail
need=()
for pkg in gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm rt-tests; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || need+=("$pkg")
done
if [ ${#need[@]} -eq 0 ]; then
  # name then version for each, as "tool version"
  echo "ensure_packages: present: arm-none-eabi-gcc $(arm-none-eabi-gcc -dumpversion)," \
       "qemu-system-arm $(qemu-system-arm --version | head -n1 | awk '{print $4}')," \
       "cyclictest $(dpkg-query -W -f='${Version}' rt-tests)"
  exit 0
fi
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    sudo_cmd=(sudo -n)
  else
    echo "ensure_packages: error: need root or password-less sudo to apt-get install ${need[*]}" >&2
    exit 2
  fi
fi
echo "ensure_packages: installing ${need[*]} with apt-get"
export DEBIAN_FRONTEND=noninteractive
if ! { "${sudo_cmd[@]}" apt-get update -qq &&
       "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${need[@]}"; } \
       >/tmp/ensure_packages.log 2>&1; then
  echo "ensure_packages: apt-get failed, see /tmp/ensure_packages.log" >&2
  exit 1
fi
