#!/usr/bin/env bash
# Installs the Debian packages dpwsweep needs to build, test and run; skips what is
# already installed. Idempotent; run as root on Debian 12 (bookworm).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libopencv-dev libosmesa6-dev
  libsqlite3-dev sqlite3
  libspdlog-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libssl-dev openssl
  gnuplot-nox iproute2 procps curl
  clang libclang-rt-14-dev
  libcpp-httplib-dev libjs-chart.js chromium
  python3 python3-venv python3-pip python3-pandas python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "error: missing packages (${missing[*]}); run as root or install them yourself" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
