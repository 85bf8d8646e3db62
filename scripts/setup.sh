#!/usr/bin/env bash
# Installs the Debian packages the project needs (idempotent: skips what is
# installed; runs apt-get update once, only when something is missing).
set -euo pipefail
packages=(
  cmake gcc g++ make clang-format
  clang-14 libclang-rt-14-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libyaml-cpp-dev libeigen3-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libssl-dev openssl
  pkgconf libcpp-httplib-dev chromium
  cyclonedds-dev cyclonedds-tools
  python3-numpy python3-matplotlib python3-yaml python3-pytest python3-scipy
  procps bc curl
  iproute2 nftables iputils-ping iptables libnetfilter-queue-dev
  munge slurmctld slurmd slurm-client
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: must run as root to install packages (missing: ${missing[*]})" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
