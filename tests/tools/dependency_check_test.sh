#!/usr/bin/env bash
# configure fails, naming the Debian package, when one dependency is missing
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
expect libmujoco-dev -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON
PKG_CONFIG_LIBDIR=$tmp/none PKG_CONFIG_PATH= expect libode-dev
exit $fail
