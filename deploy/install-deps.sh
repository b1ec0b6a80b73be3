#!/usr/bin/env bash
# Installs exactly the Debian 12 (bookworm) packages uavrecon needs to build, test and run.
# Idempotent: when every package is already installed it returns in about a second without
# touching the network. Runs as root, or through sudo when it is available.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config clang-format
  # API contract: protobuf and gRPC with their compilers
  libprotobuf-dev protobuf-compiler libgrpc++-dev protobuf-compiler-grpc
  # core libraries
  libabsl-dev libeigen3-dev libssl-dev
  # simulation: rendering, physics, meshes
  libembree-dev libbullet-dev libassimp-dev
  # perception and geometry
  libopencv-dev libceres-dev libpcl-dev
  # service: storage, HTTP, CLI, JSON
  libsqlite3-dev sqlite3 libcpp-httplib-dev libcli11-dev nlohmann-json3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # web viewer (three.js from npm) and its browser tests (/usr/bin/chromium)
  nodejs npm chromium
  # the Kubernetes manifest test (tests/deploy) reads YAML with Debian's python3
  python3-yaml
)

missing=()
for package in "${packages[@]}"; do
  # NodeSource's nodejs bundles npm and conflicts with Debian's npm package: the command is enough.
  if [ "$package" = npm ] && command -v npm >/dev/null 2>&1; then continue; fi
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}" >&2
if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "install-deps: must run as root or with sudo to install: ${missing[*]}" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
