#!/usr/bin/env bash
# configure fails, naming the Debian package, when one dependency is missing;
# the benchmark peers (MuJoCo, Google Benchmark) are missing only with EVOROF_BENCHMARKS=ON
set -u
src=$1 fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
expect() {  # expect PACKAGE CMAKE-ARGS... : configure must fail and name PACKAGE
  local package=$1; shift
  local dir="$tmp/b$RANDOM"
  if out=$(cmake -S "$src" -B "$dir" "$@" 2>&1); then
    echo "configure succeeded without $package"; fail=1
  elif ! tr -s ' \n' ' ' <<<"$out" | grep -q "install the Debian package '$package"; then
    echo "configure failed without $package but did not name it:"; echo "$out" | tail -5; fail=1
  fi
}
expect libtinyxml2-dev -DCMAKE_DISABLE_FIND_PACKAGE_tinyxml2=ON
expect liburdfdom-dev -DCMAKE_DISABLE_FIND_PACKAGE_urdfdom=ON
expect libtomlplusplus-dev -DCMAKE_DISABLE_FIND_PACKAGE_tomlplusplus=ON
expect libspdlog-dev -DCMAKE_DISABLE_FIND_PACKAGE_spdlog=ON
expect libmujoco-dev -DEVOROF_BENCHMARKS=ON -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON
expect libbenchmark-dev -DEVOROF_BENCHMARKS=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON
# ... and only then: with EVOROF_BENCHMARKS=OFF configure succeeds without both
no_peers=(-DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON)
if ! out=$(cmake -S "$src" -B "$tmp/nobench" -DEVOROF_BENCHMARKS=OFF "${no_peers[@]}" 2>&1); then
  echo "configure with EVOROF_BENCHMARKS=OFF failed without MuJoCo and Google Benchmark:"
  echo "$out" | tail -5; fail=1
fi
PKG_CONFIG_LIBDIR=$tmp/none PKG_CONFIG_PATH= expect libode-dev
exit $fail
