#!/usr/bin/env bash
# The physics boundary of robot3d, checked in the sources: ODE is private to
# robot3d (no header includes <ode/...>, robot3d/sim/ode_world.h is included
# by robot3d's .cc files only) and ODE's global generator is seeded in one
# place (robot3d/common/ode_library.cc, SeedOde). Raw-ODE users outside
# robot3d are listed here and link ODE themselves.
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

# <ode/...>: only robot3d's .cc files and robot3d/sim/ode_world.h, plus the listed raw-ODE users
while read -r f; do
  case $f in
    robot3d/*.cc | robot3d/sim/ode_world.h) ;;
    *) echo "$f" | grep -qE "$raw_ode_users" || say "$f includes <ode/...>" ;;
  esac
done < <(sources | xargs grep -lE '^\s*#\s*include\s*<ode/' 2>/dev/null)

# ode_world.h: only robot3d's .cc files
while read -r f; do
  case $f in
    robot3d/*.cc) ;;
    *) say "$f includes robot3d/sim/ode_world.h (private to robot3d's .cc files)" ;;
  esac
done < <(sources | xargs grep -lE '^\s*#\s*include\s*"robot3d/sim/ode_world\.h"' 2>/dev/null)

# dRandSetSeed: only SeedOde
while read -r f; do
  [ "$f" = robot3d/common/ode_library.cc ] || say "$f calls dRandSetSeed (seed ODE through SeedOde)"
done < <(sources | xargs grep -lE '\bdRandSetSeed\s*\(' 2>/dev/null)

# SeedOde: called by State (and its own test) only
while read -r f; do
  case $f in
    robot3d/sim/state.cc | robot3d/common/ode_library.* | tests/robot3d/common/ode_library_test.cc) ;;
    tools/benchmarks/robot3d/bare_ode_benchmark.cc) ;;  # seeds its bare world as State seeds its own
    *) say "$f calls SeedOde (State seeds ODE from SimOptions::seed)" ;;
  esac
done < <(sources | xargs grep -lE '\bSeedOde\s*\(' 2>/dev/null)

[ $fail = 0 ] && echo "ODE boundary: ok"
exit $fail
