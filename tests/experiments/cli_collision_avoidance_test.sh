#!/usr/bin/env bash
# evorof run experiments/collision_avoidance.toml, shortened: the run's files
# (collisions.csv, best/trajectory.csv, best/replay.json), the summary's keys, and the
# same seed giving the same files.
source "$(dirname "$0")/../common/cli_test.sh"
py=/usr/bin/python3
short=(--set stop.max_evaluations=20 --set environment.evaluation_s=1.0
       --set environment.recovery_s=0.2 --set environment.replay_s=4.0
       --set environment.replay_starts=3 --set environment.validation_s=0.5 --quiet)
"$evorof" run experiments/collision_avoidance.toml --seed 3 --out "$tmp/a" "${short[@]}" >"$tmp/a.out"
check "[ $? -eq 0 ]" "the run exited non-zero"
"$py" - "$tmp/a" "$tmp/a.out" <<'PY' || fail=1
import csv, json, sys
run, out = sys.argv[1], sys.argv[2]
summary = json.loads(open(out).read().strip().splitlines()[-1])
for key in ("collisions_per_min", "distance_m", "cells_visited", "replay"):
    assert key in summary, (key, summary)
assert summary["evolution"] == "on-board", summary["evolution"]
# the file's finalists: the best ever and the population (15), validated; the chosen is the best
validation = summary["validation"][0]
assert validation["finalists"] in (15, 16), validation
assert summary["islands"][0]["best_individual"] == validation["individual"], summary
rows = list(csv.DictReader(open(run + "/collisions.csv")))
assert len(rows) == 20, len(rows)
assert [int(r["evaluation"]) for r in rows] == list(range(20))
life = [float(r["life_s"]) for r in rows]
assert all(b > a for a, b in zip(life, life[1:])), life  # on-line: the robot's life goes on
assert abs(life[-1] - 20 * 1.2) < 1e-6, life[-1]
replay = json.load(open(run + "/best/replay.json"))
assert replay["starts"] == 3 and len(replay["runs"]) == 3, replay
assert replay["collisions_per_min"] == summary["collisions_per_min"]
traj = list(csv.DictReader(open(run + "/best/trajectory.csv")))
assert set(traj[0]) == {"t", "com.x", "com.y"}, traj[0]
assert len(traj) == 1 + 200, len(traj)  # the first start: 4 s of 20 ms ticks, and t = 0
fitness = list(csv.DictReader(open(run + "/fitness.csv")))
assert "collisions_per_min" in fitness[0] and "cells_visited" in fitness[0], fitness[0]
PY
"$evorof" run experiments/collision_avoidance.toml --seed 3 --out "$tmp/b" "${short[@]}" >/dev/null
check "cmp -s '$tmp/a/collisions.csv' '$tmp/b/collisions.csv'" "same seed, different collisions.csv"
check "cmp -s '$tmp/a/best/replay.json' '$tmp/b/best/replay.json'" "same seed, different replay"
# replay-run: with the run's own settings it repeats best/replay.json; other arenas, starts
"$evorof" replay-run "$tmp/a" --csv "$tmp/first.csv" >"$tmp/replay.out"
check "[ $? -eq 0 ]" "replay-run exited non-zero"
"$py" - "$tmp/a/best/replay.json" "$tmp/replay.out" "$tmp/first.csv" "$tmp/a/best/trajectory.csv" <<'PY' || fail=1
import json, sys
saved = json.load(open(sys.argv[1]))
line = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])
assert line["command"] == "replay-run", line
for key in ("collisions_per_min", "distance_m", "cells_visited", "runs"):
    assert line[key] == saved[key], (key, line[key], saved[key])
assert open(sys.argv[3]).read() == open(sys.argv[4]).read()
PY
"$evorof" replay-run "$tmp/a" --arena models/arenas/walls.arena --starts 2 --duration 2 >"$tmp/walls.out"
check "grep -q '\"arena\":\"models/arenas/walls.arena\"' '$tmp/walls.out'" "replay-run --arena"
check "grep -q '\"starts\":2' '$tmp/walls.out'" "replay-run --starts"
# the rendering flags of robot3d run: snapshots and a filmstrip with another camera, colours
"$evorof" replay-run "$tmp/a" --duration 1 --snapshot 0.5 --snapshot-dir "$tmp" --filmstrip "$tmp/strip.png" \
  --every 0.5 --camera top --colour id --size 160x120 >/dev/null
check "[ $? -eq 0 ] && [ -s '$tmp/snapshot_0.500s.png' ] && [ -s '$tmp/strip.png' ]" \
  "replay-run --snapshot/--filmstrip/--camera"
expect_error "--camera" "$evorof" replay-run "$tmp/a" --camera side
expect_error "not a run directory" "$evorof" replay-run "$tmp/nothing"
expect_error "--starts" "$evorof" replay-run "$tmp/a" --starts 0
expect_error "no/such.arena" "$evorof" replay-run "$tmp/a" --arena no/such.arena

# off-line: every evaluation from its own start pose; a run stopped early and resumed writes
# what a run through writes
"$evorof" run experiments/collision_avoidance.toml --seed 3 --out "$tmp/c" "${short[@]}" \
  --set 'environment.mode="off-line"' --set environment.starts=2 --set run.checkpoint_interval_s=0 >/dev/null
check "[ $? -eq 0 ]" "the off-line run exited non-zero"
# resume: the run without its summary, a stray row after the checkpoint, continued
cp -r "$tmp/c" "$tmp/e" && rm "$tmp/e/summary.json" && echo "999,9,9,9,9,9,9,9" >>"$tmp/e/collisions.csv"
"$evorof" run --resume "$tmp/e" --quiet >/dev/null
check "[ $? -eq 0 ]" "the resumed run exited non-zero"
check "cmp -s '$tmp/c/collisions.csv' '$tmp/e/collisions.csv'" "resumed collisions.csv differs"
check "cmp -s '$tmp/c/fitness.csv' '$tmp/e/fitness.csv'" "resumed fitness.csv differs"
expect_error "environment.mode" "$evorof" run experiments/collision_avoidance.toml --out "$tmp/d" \
  --set 'environment.mode="sometimes"'
exit $fail
