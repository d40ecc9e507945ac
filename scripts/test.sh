#!/usr/bin/env bash
# Every test on a fresh Debian machine: install packages, build Release with -Werror and run the
# whole suite, then rebuild under ASan/UBSan (unit tests), run the two libFuzzer targets (clang)
# for a fixed number of inputs and, when the server is built, TSan (server tests). CI (.ci/run)
# runs exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs="$(nproc)"

echo "== release: all tests"
scripts/build.sh release
ctest --preset release -j "$jobs"

echo "== asan+ubsan: unit tests"
scripts/build.sh asan
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --preset asan -j "$jobs"

echo "== fuzz: the scene reader and the request framing + JSON-RPC layer, a fixed number of inputs"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$jobs" --target scene_fuzz rpc_fuzz
UBSAN_OPTIONS=print_stacktrace=1 ctest --preset fuzz -j "$jobs"

if [ -f server/CMakeLists.txt ]; then
  echo "== tsan: server tests"
  # Only what the server tests run: the daemon, the client and the two test programs.
  cmake --preset tsan >/dev/null
  cmake --build --preset tsan -j "$jobs" --target grainstormd grainstorm server_unit_tests \
    server_daemon_tests
  TSAN_OPTIONS=halt_on_error=1 ctest --preset tsan -j "$jobs"
fi
