#!/usr/bin/env bash
# The physics boundary of robot3d, checked in the sources: ODE is private to the ODE engine
# (only the .cc files of robot3d/physics/ode/ include <ode/...>; no header does) and ODE's
# global generator is set in one place (robot3d/physics/ode/ode_library.cc, SeedOde), called
# by the ODE engine only. Raw-ODE users outside robot3d are listed here and link ODE themselves.
set -u
root=$1
cd "$root" || exit 1
fail=0
say() { echo "FAIL: $*"; fail=1; }
sources() {
  { git ls-files -- evorof robot3d experiments tools tests 2>/dev/null ||
    find evorof robot3d experiments tools tests -type f; } | grep -E '\.(h|hpp|cc|cpp)$'
}
raw_ode_users='^(tests/robot3d/common/ode_library_test\.cc|tools/benchmarks/robot3d/bare_ode_benchmark\.cc)$'

# <ode/...>: only the ODE engine's .cc files, plus the listed raw-ODE users
while read -r f; do
  case $f in
    robot3d/physics/ode/*.cc) ;;
    *) echo "$f" | grep -qE "$raw_ode_users" || say "$f includes <ode/...>" ;;
  esac
done < <(sources | xargs grep -lE '^\s*#\s*include\s*<ode/' 2>/dev/null)

# dRandSetSeed: only SeedOde
while read -r f; do
  [ "$f" = robot3d/physics/ode/ode_library.cc ] || say "$f calls dRandSetSeed (seed ODE through SeedOde)"
done < <(sources | xargs grep -lE '\bdRandSetSeed\s*\(' 2>/dev/null)

# SeedOde: called by the ODE engine (and its own test) only
while read -r f; do
  case $f in
    robot3d/physics/ode/*) ;;
    tests/robot3d/common/ode_library_test.cc) ;;
    tools/benchmarks/robot3d/bare_ode_benchmark.cc) ;;  # seeds its bare world as the engine seeds its own
    *) say "$f calls SeedOde (the ODE engine seeds ODE from SimOptions::seed)" ;;
  esac
done < <(sources | xargs grep -lE '\bSeedOde\s*\(' 2>/dev/null)

[ $fail = 0 ] && echo "ODE boundary: ok"
exit $fail
