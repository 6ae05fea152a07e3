#!/usr/bin/env bash
# evorof stands alone: a program linked with evorof::evorof only runs, and neither it nor
# anything it loads is ODE, GL/OSMesa or assimp (it links with --no-as-needed, so every
# shared library on its link line is a dependency ldd reports).
#   evorof_alone_test.sh EVOROF_ALONE [LINKS_ODE]
# LINKS_ODE (e.g. build/bin/robot3d) is a program that does link ODE: the same check must
# reject it, so the check is known to catch what it looks for.
set -u
probe=$1 control=${2:-}
forbidden='lib(ode|OSMesa|GL[A-Za-z0-9_]*|EGL|OpenGL|glapi|assimp)[.-]'
fail=0
forbidden_libs() { ldd "$1" | grep -E "$forbidden"; }
if ! out=$("$probe"); then
  echo "evorof_alone failed: $out"; fail=1
else
  echo "$out"
fi
if libs=$(forbidden_libs "$probe"); then
  echo "a program linked with evorof::evorof alone loads ODE, GL/OSMesa or assimp:"
  echo "$libs"; fail=1
fi
if [ -n "$control" ] && ! forbidden_libs "$control" >/dev/null; then
  echo "the check found no ODE in $control, which links it: the check is broken"; fail=1
fi
exit $fail
