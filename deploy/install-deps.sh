#!/usr/bin/env bash
# Installs exactly the Debian 12 (bookworm) packages uavrecon needs to build, test and run.
# Idempotent: when every package is already installed it returns in about a second without
# touching the network. Runs as root, or through sudo when it is available.
#
#   install-deps.sh               everything: build, format, tests, benchmarks, browser tests
#   install-deps.sh --build-only  only what building the server, the CLI and the viewer needs
#                                 (the container's build stage: no chromium, no test libraries)
#   install-deps.sh --runtime     only the shared libraries the built binaries load
#                                 (the container's runtime stage)
set -euo pipefail

# What building uavrecon-server, uavrecon and the web viewer needs.
build_packages=(
  # toolchain
  build-essential cmake pkg-config
  # API contract: protobuf and gRPC with their compilers
  libprotobuf-dev protobuf-compiler libgrpc++-dev protobuf-compiler-grpc
  # core libraries
  libabsl-dev libeigen3-dev libssl-dev
  # simulation: rendering, physics, meshes
  libembree-dev libbullet-dev libassimp-dev
  # perception and geometry
  libopencv-dev libpcl-dev
  # the dense surface model: TSDF fusion and meshing (sim/dense)
  libopen3d-dev
  # the coverage planner's occupancy map of observed and unknown space (sim/occupancy)
  liboctomap-dev
  # service: storage, HTTP, CLI, JSON
  libsqlite3-dev libcpp-httplib-dev libcli11-dev nlohmann-json3-dev
  # web viewer (three.js from npm)
  nodejs npm
)

# What development needs on top: formatting, the sqlite3 shell, tests and benchmarks, and the
# viewer's browser tests (/usr/bin/chromium).
dev_packages=(
  clang-format sqlite3
  libgtest-dev libgmock-dev libbenchmark-dev
  chromium
  # the Kubernetes manifest test (tests/deploy) reads YAML with Debian's python3
  python3-yaml
  # the Python client and planner package (clients/python, issue 21): its stubs are generated
  # with protobuf-compiler-grpc's grpc_python_plugin, its tests run with pytest
  python3-grpcio python3-protobuf python3-numpy python3-pytest
  # `make fuzz`: clang with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
)

# The shared libraries uavrecon-server and uavrecon load (their DT_NEEDED entries, each mapped
# to its package with `readelf -d BINARY` + `dpkg -S`; apt brings the libraries those load).
# Keep in step with build_packages: a new -dev package usually means a new runtime package
# here. deploy/Dockerfile fails its build if a library of either binary is not found.
runtime_packages=(
  libc6 libgcc-s1 libstdc++6
  libprotobuf32 libgrpc29 libgrpc++1.51 libabsl20220623 libssl3
  libembree3-3 libbullet3.24 libassimp5
  libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 libopencv-features2d406
  libopencv-calib3d406
  libpcl-common1.13 libpcl-kdtree1.13 libpcl-octree1.13 libpcl-search1.13
  # the dense model: Open3D and the OpenMP runtime its loops (and ours) link
  libopen3d0.16 libgomp1
  # the coverage planner's occupancy map
  liboctomap1.9
  libsqlite3-0 libcpp-httplib0.11
)

case "${1:-}" in
  "") packages=("${build_packages[@]}" "${dev_packages[@]}") ;;
  --build-only) packages=("${build_packages[@]}") ;;
  --runtime) packages=("${runtime_packages[@]}") ;;
  *)
    echo "install-deps: unknown option '$1' (expected nothing, --build-only or --runtime)" >&2
    exit 2
    ;;
esac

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
