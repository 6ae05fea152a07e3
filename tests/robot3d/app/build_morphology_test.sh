#!/usr/bin/env bash
# tools/build_morphology: bad descriptions (overlapping modules among them) exit 2 naming
# file and line; a generated organism passes robot3d check with the expected modules and joints.
set -u
bin=$1/robot3d root=$2
tool="/usr/bin/python3 $root/tools/build_morphology"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
say() { echo "FAIL: $*"; fail=1; }
bad() {  # expected-message description-lines...
  local expected=$1; shift
  printf '%s\n' "$@" >"$tmp/bad.txt"
  $tool --out "$tmp/out" "$tmp/bad.txt" >/dev/null 2>"$tmp/err"; local rc=$?
  [ $rc -eq 2 ] || say "'$expected': exit $rc, expected 2"
  grep -qF -- "$expected" "$tmp/err" || say "'$expected' not in: $(cat "$tmp/err")"
  grep -q Traceback "$tmp/err" && say "'$expected': Python traceback"
}
bad "bad.txt:3: module 'a' has no port 'nope'" "robot x" "module a backbone" "module b backbone a nope front 0"
bad "bad.txt:3: no module model models/wheelie.urdf" "robot x" "module a backbone" "module b wheelie a back front 0"
bad "bad.txt:3: parent module 'zz' is not defined above" "robot x" "module a backbone" "module b backbone zz back front 0"
bad "bad.txt:3: orientation 'ninety' is not a finite number (degrees)" "robot x" "module a backbone" "module b backbone a back front ninety"
bad "bad.txt:3: every module but the first docks to a parent" "robot x" "module a backbone" "module b backbone"
bad "bad.txt:4: port 'back' of 'a' is already used" "robot x" "module a backbone" "module b backbone a back front 0" "module c backbone a back front 0"
bad "bad.txt:3: duplicate module 'a'" "robot x" "module a backbone" "module a backbone a back front 0"
bad "bad.txt:3: port 'back' is not on the root link" "robot x" "module a backbone" "module b backbone a back back 0"
bad "bad.txt:1: expected 'robot NAME'" "garbage"
# a robot name that is a path would write outside --out; an orientation nan would write nan
bad "bad.txt:1: robot name '../../escape' cannot name a file" "robot ../../escape" "module a backbone"
bad "bad.txt:3: orientation 'nan' is not a finite number" "robot x" "module a backbone" "module b backbone a back front nan"
bad "bad.txt:3: orientation 'inf' is not a finite number" "robot x" "module a backbone" "module b backbone a back front inf"
bad "bad.txt:4: module 'c' overlaps module 'b'" "robot x" "module a backbone" "module b backbone a left front 0" "module c backbone a front left 180"

# a mixed organism: a Scout pushing a Backbone, an Active Wheel behind it
printf '%s\n' "robot train" "module s scout" "module b backbone s back front 0" "module w activewheel b back front 0" >"$tmp/train.txt"
$tool --out "$tmp/out" "$tmp/train.txt" >/dev/null || say "train did not build"
"$bin" check "$tmp/out/train.urdf" >"$tmp/check.out" || say "train check exited $?"
/usr/bin/python3 - "$tmp/check.out" <<'PY' || say "train summary"
import json, sys
d = json.loads(open(sys.argv[1]).read().splitlines()[-1])
assert d["modules"] == 3 and d["joints"] == 3 + 1 + 5 and d["fixed_joints"] == 2, d
assert abs(d["total_mass"] - (0.61 + 0.6 + 0.82)) < 1e-9, d
PY
"$bin" run "$tmp/out/train.urdf" --duration 1 >/dev/null || say "train run exited $?"
[ $fail -eq 0 ] && echo "build_morphology: all checks passed"
exit $fail
