#!/usr/bin/env bash
# evorof run experiments/coordinated_pair.toml, shortened: the run's files (pair.csv,
# best/trajectory.csv with both robots, best/replay.json), `harvests` in the summary's last
# line, the same seed giving the same files, replay-run of both islands' best, and bad input.
source "$(dirname "$0")/../common/cli_test.sh"
py=/usr/bin/python3
short=(--set stop.max_evaluations=20 --set environment.episode_s=2.0
       --set environment.replay_s=2.0 --set environment.replay_starts=3 --quiet)
"$evorof" run experiments/coordinated_pair.toml --seed 3 --out "$tmp/a" "${short[@]}" >"$tmp/a.out"
check "[ $? -eq 0 ]" "the run exited non-zero"
"$py" - "$tmp/a" "$tmp/a.out" <<'PY' || fail=1
import csv, json, sys
run, out = sys.argv[1], sys.argv[2]
summary = json.loads(open(out).read().strip().splitlines()[-1])
for key in ("harvests", "round_trips", "first_round_trip_evaluations", "collisions_per_min",
            "distance_m", "cells_visited", "replay"):
    assert key in summary, (key, summary)
assert len(summary["islands"]) == 2, summary["islands"]
rows = list(csv.DictReader(open(run + "/pair.csv")))
assert len(rows) == 10, len(rows)  # 20 evaluations: 10 episodes of two robots
assert [int(r["episode"]) for r in rows] == list(range(10))
assert [int(r["evaluations"]) for r in rows] == list(range(2, 22, 2))
replay = json.load(open(run + "/best/replay.json"))
assert replay["starts"] == 3 and len(replay["runs"]) == 3, replay
assert replay["harvests"] == summary["harvests"]
assert all(len(r["robots"]) == 2 for r in replay["runs"])
traj = list(csv.DictReader(open(run + "/best/trajectory.csv")))
assert list(traj[0]) == ["t", "r0.com.x", "r0.com.y", "r1.com.x", "r1.com.y"], list(traj[0])
assert len(traj) == 1 + 100, len(traj)  # the first start: 2 s of 20 ms ticks, and t = 0
fitness = list(csv.DictReader(open(run + "/fitness.csv")))
assert {r["island"] for r in fitness} == {"0", "1"}
assert "harvests" in fitness[0] and "approach" in fitness[0], fitness[0]
PY
"$evorof" run experiments/coordinated_pair.toml --seed 3 --out "$tmp/b" "${short[@]}" >/dev/null
check "cmp -s '$tmp/a/pair.csv' '$tmp/b/pair.csv'" "same seed, different pair.csv"
check "cmp -s '$tmp/a/best/replay.json' '$tmp/b/best/replay.json'" "same seed, different replay"
# replay-run: with the run's own settings it repeats best/replay.json
"$evorof" replay-run "$tmp/a" --csv "$tmp/first.csv" >"$tmp/replay.out"
check "[ $? -eq 0 ]" "replay-run exited non-zero"
"$py" - "$tmp/a/best/replay.json" "$tmp/replay.out" "$tmp/first.csv" "$tmp/a/best/trajectory.csv" <<'PY' || fail=1
import json, sys
saved = json.load(open(sys.argv[1]))
line = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])
assert line["command"] == "replay-run", line
for key in ("harvests", "collisions_per_min", "distance_m", "cells_visited", "runs"):
    assert line[key] == saved[key], (key, line[key], saved[key])
assert open(sys.argv[3]).read() == open(sys.argv[4]).read()
PY
"$evorof" replay-run "$tmp/a" --starts 2 --duration 1 --seed 5 >"$tmp/other.out"
check "grep -q '\"starts\":2' '$tmp/other.out'" "replay-run --starts"
check "grep -q '\"harvests\":' '$tmp/other.out'" "replay-run prints harvests"
expect_error "walls.arena" "$evorof" replay-run "$tmp/a" --arena models/arenas/walls.arena
# a bad key in the file: exit 2, one line naming the file, the line and the key
printf '[environment]\ntype = "coordinated_pair"\ndwell_s = -1\n' >"$tmp/bad.toml"
expect_error "$tmp/bad.toml:3: environment.dwell_s" "$evorof" run "$tmp/bad.toml" --out "$tmp/c"
printf '[environment]\ntype = "coordinated_pair"\n\nzones = 3\n' >"$tmp/unknown.toml"
expect_error "$tmp/unknown.toml:4: environment.zones" "$evorof" run "$tmp/unknown.toml" --out "$tmp/d"
expect_error "environment.robot1" "$evorof" run experiments/coordinated_pair.toml --out "$tmp/e" \
  --set 'environment.robot1="models/scout.urdf"'
exit $fail
