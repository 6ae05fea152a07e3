#!/usr/bin/env bash
# Published robot descriptions that this project did not write (Debian's dart-doc: the KUKA
# KR5 arm with STL meshes, the 52-link DRC-Hubo humanoid, Atlas with COLLADA meshes through
# package://) pass `check` and simulate 5 s of the sine gait without diverging on every engine
# of the build; Atlas's full file, whose neck joint names a link it lacks, is rejected with
# exit code 2.
set -u
bin=$1 fail=0
data=/usr/share/doc/dart/data
[ -d "$data/urdf" ] || { echo "dart-doc is not installed (tools/setup installs it)"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/atlas_description" && ln -s "$data/sdf/atlas" "$tmp/atlas_description/meshes_v3"
field() { /usr/bin/python3 -c "import json,sys; print(json.loads(sys.stdin.read().splitlines()[-1])['$1'])"; }
robot() {  # robot NAME MIN_LINKS URDF [ARGS...]
  local name=$1 min_links=$2 urdf=$3; shift 3
  local out rc
  out=$("$bin/robot3d" check "$urdf" "$@" 2>&1); rc=$?
  [ $rc -eq 0 ] || { echo "$name: check exited $rc: $out"; fail=1; return; }
  [ "$(field valid <<<"$out")" = True ] || { echo "$name: check says invalid"; fail=1; }
  [ "$(field links <<<"$out")" -ge "$min_links" ] || { echo "$name: fewer than $min_links links"; fail=1; }
  for engine in $engines; do
    out=$("$bin/robot3d" run "$urdf" "$@" --duration 5 --engine "$engine" 2>&1); rc=$?
    [ $rc -eq 0 ] || { echo "$name ($engine): run exited $rc: $(tail -1 <<<"$out")"; fail=1; continue; }
    [ "$(field diverged <<<"$out")" = False ] || { echo "$name ($engine): diverged"; fail=1; }
  done
}
# the engines of this build, as `robot3d run --help` lists them
engines=$("$bin/robot3d" run --help | sed -n 's/.*physics engine: \([a-z, ]*\) (default.*/\1/p' | tr -d ,)
[ -n "$engines" ] || { echo "robot3d run --help lists no engine"; exit 1; }
robot kr5 8 "$data/urdf/KR5/KR5 sixx R650.urdf"
robot drchubo 50 "$data/urdf/drchubo/drchubo.urdf" --package "drchubo=$data/urdf/drchubo"
ROS_PACKAGE_PATH=$tmp robot atlas 30 "$data/sdf/atlas/atlas_v3_no_head.urdf"
err=$("$bin/robot3d" check "$data/sdf/atlas/atlas_v3.urdf" --package "atlas_description=$tmp/atlas_description" 2>&1 >/dev/null); rc=$?
[ $rc -eq 2 ] || { echo "atlas_v3.urdf: exit $rc, expected 2"; fail=1; }
grep -q "atlas_v3.urdf:719: joint 'neck_ry'" <<<"$err" || { echo "atlas_v3.urdf: unexpected error: $err"; fail=1; }
exit $fail
