#!/usr/bin/env bash
# RamanBench set-up: installs what is missing (Debian 12 packages, as root or through sudo),
# checks that every tool it installed works, builds, and runs either the main job or the whole
# test suite. docs/testing.md says what each package is for.
#
#   ./setup.sh demo [ARGS...]   build, then `ramanbench demo ARGS...`
#   ./setup.sh test             build, run every test, then again under ASan+UBSan with the fuzzers
set -euo pipefail
cd "$(dirname "$0")"

# What the build needs: compilers and every library cmake/Dependencies.cmake finds.
BUILD_PACKAGES=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libusb-1.0-0-dev libmodbus-dev libhidapi-dev
  libimgui-dev libstb-dev libglfw3-dev libgl-dev libopencv-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libexpected-dev libspdlog-dev libfmt-dev
  libhdf5-dev zlib1g-dev
)
# What the tests import or execute, Debian "Recommends" they rely on included (installs use
# --no-install-recommends, as a minimal machine would).
TEST_PACKAGES=(
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev binutils clang-format-14
  libumockdev-dev umockdev
  mbpoll
  python3 python3-pymodbus python3-serial python3-serial-asyncio python3-typer
  python3-h5py python3-numpy
  xvfb xauth libgl1-mesa-dri fonts-dejavu-core
  nodejs npm ca-certificates
)

install_packages() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  # A machine whose node and npm come from elsewhere (on PATH) keeps them.
  if command -v node >/dev/null && command -v npm >/dev/null; then
    local keep=()
    for p in "${missing[@]}"; do [[ $p == nodejs || $p == npm ]] || keep+=("$p"); done
    missing=("${keep[@]}")
  fi
  [[ ${#missing[@]} -eq 0 ]] && return 0
  echo "setup: installing ${missing[*]}"
  local sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# need PACKAGE COMMAND...: the command must work, or set-up stops with one line naming the package.
need() {
  local pkg=$1; shift
  if ! "$@" >/dev/null 2>&1; then
    echo "setup: '$*' does not work: $pkg is missing or broken (apt-get install --reinstall $pkg)" >&2
    exit 1
  fi
}

check_build_tools() {
  need g++ g++ --version
  need cmake cmake --version
  need ninja-build ninja --version
  need pkg-config pkg-config --version
}

check_test_tools() {
  need "clang libclang-rt-14-dev (libFuzzer)" bash -c \
    'echo "extern \"C\" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }" |
     clang++ -fsanitize=fuzzer,address -x c++ - -o "$(mktemp -u)"'
  need binutils readelf --version
  need clang-format-14 clang-format-14 --version
  need umockdev umockdev-wrapper true
  need mbpoll mbpoll -h
  need "python3-pymodbus python3-serial python3-serial-asyncio" /usr/bin/python3 -c 'import pymodbus.server, serial, serial_asyncio'
  need "python3-h5py python3-numpy" /usr/bin/python3 -c 'import h5py, numpy'
  need xvfb xvfb-run --help
  need xvfb Xvfb -help
  need xauth bash -c 'command -v xauth'
  need libgl1-mesa-dri bash -c 'ls /usr/lib/*/dri/swrast_dri.so'
  need fonts-dejavu-core test -f /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
  need nodejs node --version
  need npm npm --version
}

configure() {  # configure DIR [cmake args...]
  local dir=$1; shift
  cmake -S . -B "$dir" -G Ninja -Wno-dev "$@" >/dev/null
}

# run_ctest DIR LABELS: every test, then the gate that fails on a skipped test or a label
# that ran none (tests/ci/check_ctest_run.py).
run_ctest() {
  local dir=$1 labels=$2
  ctest --test-dir "$dir" -j2 --output-on-failure --timeout 900 --output-junit ctest-junit.xml
  /usr/bin/python3 tests/ci/check_ctest_run.py "$dir" "$dir/ctest-junit.xml" --labels "$labels"
}

LABELS=usb,hid,camera,xvfb,interop,acquire,demo,laser,series,gui,install

mode=${1:-}
[[ $# -gt 0 ]] && shift
case "$mode" in
  demo)
    install_packages "${BUILD_PACKAGES[@]}"
    check_build_tools
    configure build/main -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRAMANBENCH_BUILD_TESTS=AUTO
    cmake --build build/main -j2 --target ramanbench
    exec build/main/ramanbench demo "$@"
    ;;
  test)
    install_packages "${BUILD_PACKAGES[@]}" "${TEST_PACKAGES[@]}"
    check_build_tools
    check_test_tools
    echo "== build (g++, warnings as errors)"
    configure build/main -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRAMANBENCH_BUILD_TESTS=ON
    cmake --build build/main -j2
    echo "== tests"
    run_ctest build/main "$LABELS"
    echo "== build (clang, AddressSanitizer + UndefinedBehaviorSanitizer, libFuzzer targets)"
    configure build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      -DRAMANBENCH_SANITIZE=ON -DRAMANBENCH_FUZZ=ON -DRAMANBENCH_BUILD_TESTS=ON
    cmake --build build/asan -j2
    echo "== tests under ASan+UBSan, then the fuzzers"
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    run_ctest build/asan "${LABELS/,install/},fuzz"
    ;;
  *)
    echo "usage: ./setup.sh demo [--out DIR] | ./setup.sh test" >&2
    exit 2
    ;;
esac
