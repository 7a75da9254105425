#!/usr/bin/env bash
# RamanBench set-up: installs what is missing (Debian 12 packages, as root or through sudo),
# builds, and runs either the main job or the whole test suite.
#
#   ./setup.sh demo [ARGS...]   build, then `ramanbench demo ARGS...`
#   ./setup.sh test             build, run every test, then again under ASan+UBSan with the fuzzers
set -euo pipefail
cd "$(dirname "$0")"

BUILD_PACKAGES=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libusb-1.0-0-dev libmodbus-dev libhidapi-dev
  libimgui-dev libglfw3-dev libgl-dev libopencv-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libexpected-dev libspdlog-dev libfmt-dev
  libhdf5-dev zlib1g-dev
)
TEST_PACKAGES=(
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  libumockdev-dev umockdev
  mbpoll python3-pymodbus
  xvfb xauth libgl1-mesa-dri fonts-dejavu-core
  python3-h5py
)

install_packages() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  # node and npm (interoperability tests) come with the machine's nodejs; Debian's npm otherwise.
  if [[ " $* " == *" clang "* ]] && ! command -v npm >/dev/null; then missing+=(nodejs npm); fi
  [[ ${#missing[@]} -eq 0 ]] && return 0
  echo "setup: installing ${missing[*]}"
  local sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

configure() {  # configure DIR [cmake args...]
  local dir=$1; shift
  cmake -S . -B "$dir" -G Ninja -Wno-dev "$@" >/dev/null
}

mode=${1:-}
[[ $# -gt 0 ]] && shift
case "$mode" in
  demo)
    install_packages "${BUILD_PACKAGES[@]}"
    configure build/main -DCMAKE_BUILD_TYPE=RelWithDebInfo
    cmake --build build/main -j2 --target ramanbench
    exec build/main/ramanbench demo "$@"
    ;;
  test)
    install_packages "${BUILD_PACKAGES[@]}" "${TEST_PACKAGES[@]}"
    echo "== build (g++, warnings as errors)"
    configure build/main -DCMAKE_BUILD_TYPE=RelWithDebInfo
    cmake --build build/main -j2
    echo "== tests"
    ctest --test-dir build/main -j2 --output-on-failure --timeout 900
    echo "== build (clang, AddressSanitizer + UndefinedBehaviorSanitizer, libFuzzer targets)"
    configure build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      -DRAMANBENCH_SANITIZE=ON -DRAMANBENCH_FUZZ=ON
    cmake --build build/asan -j2
    echo "== tests under ASan+UBSan, then the fuzzers"
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    ctest --test-dir build/asan -j2 --output-on-failure --timeout 900
    ;;
  *)
    echo "usage: ./setup.sh demo [--out DIR] | ./setup.sh test" >&2
    exit 2
    ;;
esac
