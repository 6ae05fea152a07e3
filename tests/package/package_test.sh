#!/usr/bin/env bash
# cmake --install into a temporary prefix, then a consumer project (tests/package/consumer)
# finds the package (find_package(EvoRoF): evorof::evorof, robot3d::robot3d, robot3d::render),
# builds the first C++ snippet of docs/robot3d.md against it and runs it; the pkg-config file
# resolves too.  package_test.sh BUILD_DIR (run from the repository root)
set -u
build=$1 fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
say() { echo "FAILED: $*"; fail=1; }
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" 2>&1 \
  || { cat "$tmp/install.log"; echo "FAILED: cmake --install"; exit 1; }
# no installed header includes a physics engine's header (the engines are private to robot3d)
engine_includes=$(grep -rlE '^\s*#\s*include\s*<(ode|mujoco)/' "$tmp/prefix/include" 2>/dev/null)
[ -z "$engine_includes" ] || say "installed headers include ODE or MuJoCo: $engine_includes"
[ -f "$tmp/prefix/include/robot3d/physics/physics_engine.h" ] || say "physics_engine.h not installed"
# the snippet: its #include lines on top, the rest in main
/usr/bin/python3 - "$tmp/main.cc" <<'PY' || exit 1
import re, sys
text = open("docs/robot3d.md").read()
snippet = re.search(r"```cpp\n(.*?)```", text, re.S).group(1).splitlines()
includes = [l for l in snippet if l.startswith("#include")]
body = [l for l in snippet if not l.startswith("#include")]
open(sys.argv[1], "w").write("\n".join(includes) + "\n\nint main() {\n" + "\n".join(body) +
                             "\n  return 0;\n}\n")
PY
cmake -S tests/package/consumer -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DSNIPPET_MAIN="$tmp/main.cc" -DCMAKE_BUILD_TYPE=Release >"$tmp/configure.log" 2>&1 \
  || { cat "$tmp/configure.log"; say "the consumer project does not configure"; }
cmake --build "$tmp/consumer" >"$tmp/build.log" 2>&1 \
  || { tail -30 "$tmp/build.log"; say "the docs/robot3d.md snippet does not build against the package"; }
if [ -x "$tmp/consumer/consumer" ]; then
  "$tmp/consumer/consumer" || say "the consumer exited $?"
fi
flags=$(PKG_CONFIG_PATH="$tmp/prefix/lib/pkgconfig" pkg-config --cflags --libs evorof 2>&1) \
  || say "pkg-config evorof: $flags"
[[ $flags == *"-I$tmp/prefix/lib/pkgconfig/../../include"* && $flags == *-lrobot3d* ]] \
  || say "pkg-config evorof gives: $flags"
# the snippet built with the pkg-config flags alone
# shellcheck disable=SC2086
c++ -std=c++20 "$tmp/main.cc" -o "$tmp/pc_consumer" $flags >"$tmp/pc.log" 2>&1 \
  || { tail -20 "$tmp/pc.log"; say "the snippet does not build with pkg-config --cflags --libs evorof"; }
[ -x "$tmp/pc_consumer" ] && { "$tmp/pc_consumer" || say "the pkg-config consumer exited $?"; }
exit $fail
