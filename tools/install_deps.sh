#!/usr/bin/env bash
# Installs the Debian packages granular-fdr needs; idempotent, and patient with a held apt lock.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang clang-format clang-tidy libclang-rt-14-dev
  libeigen3-dev libfftw3-dev libgsl-dev libgtest-dev libgmock-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev librandom123-dev
  python3-matplotlib python3-numpy libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo_cmd=()
[ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive

# apt may be busy (unattended upgrades, another session): retry rather than fail.
retry() {
  local attempt
  for attempt in 1 2 3 4 5 6 7 8 9 10; do
    "$@" && return 0
    echo "install_deps: '$*' failed (attempt $attempt), retrying in 15 s" >&2
    sleep 15
  done
  return 1
}

echo "install_deps: installing ${missing[*]}" >&2
retry "${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=120 update -qq
retry "${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=120 install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
