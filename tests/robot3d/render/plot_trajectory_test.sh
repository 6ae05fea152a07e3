#!/usr/bin/env bash
# tools/plot_trajectory: the PNG it writes (size from --panels and --dpi), the extent it
# reports for a known path and arena, and one-line errors with exit code 2 on bad input.
set -euo pipefail
root=$1
tool="$root/tools/plot_trajectory"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# a straight path from (0, 0) to (1, 0.5) over 10 s, with a joint column in between
awk 'BEGIN { print "t,hinge_1.angle,com.x,com.y,com.z";
            for (i = 0; i <= 100; i++) printf "%g,0.1,%g,%g,0.05\n", i * 0.1, i * 0.01, i * 0.005 }' \
  > "$dir/run.csv"
cat > "$dir/arena.txt" <<'ARENA'
# a goal and a box
ground friction 0.8
target goal 2 0 0.25
box -1 0 0.2 0.2 0.1
ARENA

out=$("$tool" "$dir/run.csv" --out "$dir/one.png")
# x 0..1, y 0..0.5: span 1 -> margin 0.05
[[ "$out" == *"x -0.050..1.050 m, y -0.050..0.550 m"* ]] || fail "extent: $out"
out=$("$tool" "$dir/run.csv" "$dir/run.csv" --arena "$dir/arena.txt" --panels 3 --dpi 100 \
      --label a --label b --out "$dir/three.png")
# the goal reaches x = 2.25, the box's corners x = -1.1: span 3.35 -> margin 0.1675
[[ "$out" == *"2 trajectories, 3 panels, x -1.268..2.417 m"* ]] || fail "extent with arena: $out"
# the box turned by 45 degrees reaches x = -1 - 0.1 sqrt(2): span 3.39 -> margin 0.17
sed 's/^box -1 0 0.2 0.2 0.1$/box -1 0 0.2 0.2 0.1 45/' "$dir/arena.txt" > "$dir/turned.txt"
out=$("$tool" "$dir/run.csv" --arena "$dir/turned.txt" --out "$dir/turned.png")
[[ "$out" == *"1 trajectories, 1 panels, x -1.311..2.420 m"* ]] || fail "extent, turned box: $out"
/usr/bin/python3 - "$dir/one.png" "$dir/three.png" <<'PY'
import struct, sys
def size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", head[16:24])
assert size(sys.argv[1]) == (630, 630), size(sys.argv[1])   # 4.2 in at 150 dpi
assert size(sys.argv[2]) == (1260, 420), size(sys.argv[2])  # 3 panels at 100 dpi
PY

# a world of two robots (robot3d run A B --csv): one trajectory per rK.com.x column pair
awk 'BEGIN { print "t,r0.j.angle,r0.com.x,r0.com.y,r0.com.z,r1.com.x,r1.com.y,r1.com.z";
            for (i = 0; i <= 10; i++) printf "%g,0,%g,0,0.05,%g,3,0.05\n", i * 0.1, i * 0.1, -i * 0.1 }' \
  > "$dir/pair.csv"
out=$("$tool" "$dir/pair.csv" --out "$dir/pair.png")
# x -1..1, y 0..3: span 3 -> margin 0.15
[[ "$out" == *"2 trajectories, 1 panels, x -1.150..1.150 m, y -0.150..3.150 m"* ]] || fail "pair: $out"

# bad input: one line on stderr, exit code 2
expect_error() {
  local expected=$1; shift
  set +e
  err=$("$tool" "$@" 2>&1 >/dev/null)
  code=$?
  set -e
  [ "$code" -eq 2 ] || fail "exit $code for $*"
  [ "$(echo "$err" | wc -l)" -eq 1 ] || fail "more than one line: $err"
  [[ "$err" == *"$expected"* ]] || fail "message '$err' lacks '$expected'"
}
printf 't,x,y\n0,1,2\n' > "$dir/nocom.csv"
printf 't,com.x,com.y,com.z\n0,1,2,3\n0.1,abc,2,3\n' > "$dir/bad.csv"
printf 'wall 0 0 1\n' > "$dir/bad_arena.txt"
expect_error "no 'com.x' column" "$dir/nocom.csv" --out "$dir/x.png"
expect_error "bad.csv:3: not a number" "$dir/bad.csv" --out "$dir/x.png"
expect_error "cannot open" "$dir/missing.csv" --out "$dir/x.png"
expect_error "bad_arena.txt:1: wall: expected 6 numbers" "$dir/run.csv" --arena "$dir/bad_arena.txt" --out "$dir/x.png"
expect_error "cannot write into" "$dir/run.csv" --out /nonexistent-dir/x.png
expect_error "--label given 1 times for 2 trajectories" "$dir/pair.csv" --label a --out "$dir/x.png"
expect_error "--panels 0" "$dir/run.csv" --panels 0 --out "$dir/x.png"
echo "plot_trajectory: ok"
