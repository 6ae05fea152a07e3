#!/usr/bin/env bash
# evorof run --resume: a run stopped at any moment and resumed writes what an uninterrupted
# run with the same seed writes (fitness.csv, generations.csv, best/, summary.json but its
# timings). Run from the repository root; $1 is build/bin.
source "$(dirname "$0")/../../common/cli_test.sh"
# summary.json without the timings
untimed() { /usr/bin/python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
for k in ('wall_time_s', 'tick_time_us', 'ticks'): d.pop(k, None)
print(json.dumps(d, sort_keys=True))" "$1"; }
same_run() {  # $1 uninterrupted, $2 resumed, $3 name
  for f in fitness.csv generations.csv config.toml $(cd "$1" && ls best/* windows.csv hinges.csv com.csv 2>/dev/null); do
    check "cmp -s '$1/$f' '$2/$f'" "$3: $f differs from the uninterrupted run's"
  done
  check "[ \"\$(untimed '$1/summary.json')\" = \"\$(untimed '$2/summary.json')\" ]" \
    "$3: summary.json differs: $(untimed "$2/summary.json" | head -c 300)"
}

# a run stopped between two generations, with the rows of the next one half written: made by
# stopping it early (max_generations), then giving it the full budget and no summary
# (checkpoints at every generation: the last one is the latest possible)
stopped_early() {  # $1 experiment, $2 seed, $3 generations to run first, $4 dir, $5 full value
  "$evorof" run "$1" --seed "$2" --out "$4" --quiet --set run.checkpoint_interval_s=0 \
    --set stop.max_generations="$3" >/dev/null 2>&1
  sed -i "s/^max_generations = $3\$/max_generations = $5/" "$4/config.toml"
  rm -f "$4/summary.json"
}

for case in "experiments/xor.toml 7 6 10000" "experiments/pole_double_markov.toml 3 40 100000"; do
  set -- $case
  name=$(basename "$1" .toml)
  "$evorof" run "$1" --seed "$2" --out "$tmp/$name-a" --quiet --set run.checkpoint_interval_s=0 \
    >"$tmp/$name-a.out" 2>&1
  stopped_early "$1" "$2" "$3" "$tmp/$name-b" "$4"
  check "[ -s '$tmp/$name-b/checkpoint.json' ]" "$name: no checkpoint.json"
  "$evorof" run --resume "$tmp/$name-b" --quiet >"$tmp/$name-b.out" 2>"$tmp/$name-b.err"
  rc=$?
  check "[ $rc -eq 0 ]" "$name: resume exited $rc: $(cat "$tmp/$name-b.err")"
  same_run "$tmp/$name-a" "$tmp/$name-b" "$name"
done

# an organism run killed (kill -9) in the middle of a generation
cat=(experiments/caterpillar_cpg.toml --seed 4 --set stop.max_generations=30 --quiet
     --set run.checkpoint_interval_s=0)
"$evorof" run "${cat[@]}" --out "$tmp/cat-a" >/dev/null 2>&1
"$evorof" run "${cat[@]}" --out "$tmp/cat-b" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  generation=$(/usr/bin/python3 -c "import json; print(json.load(open('$tmp/cat-b/checkpoint.json'))['generation'])" 2>/dev/null)
  [ "${generation:-0}" -ge 5 ] && break
  sleep 0.02
done
sleep 0.05
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
check "[ ! -e '$tmp/cat-b/summary.json' ]" "the organism run finished before it was killed"
check "[ -s '$tmp/cat-b/best/organism.json' ]" "a killed organism run has no best/organism.json"
"$evorof" run --resume "$tmp/cat-b" --quiet >"$tmp/cat-b.out" 2>"$tmp/cat-b.err"
rc=$?
check "[ $rc -eq 0 ]" "organism: resume exited $rc: $(cat "$tmp/cat-b.err")"
same_run "$tmp/cat-a" "$tmp/cat-b" "organism"
# the run's traces plot: com.csv seen from above, hinges.csv over time (one column naming)
/usr/bin/python3 tools/plot_trajectory "$tmp/cat-a/com.csv" --out "$tmp/cat-com.png" >/dev/null
check "[ \$? -eq 0 ]" "plot_trajectory cannot plot a run's com.csv"
/usr/bin/python3 tools/plot_hinges "$tmp/cat-a" --out "$tmp/cat-hinges.png" >/dev/null
check "[ \$? -eq 0 ]" "plot_hinges cannot plot a run's hinges.csv"
# replay-organism takes robot3d run's rendering flags
"$evorof" replay-organism "$tmp/cat-a" --duration 1 --snapshot 0.5 --snapshot-dir "$tmp" \
  --camera top --colour id --size 160x120 >/dev/null
check "[ \$? -eq 0 ] && [ -s '$tmp/snapshot_0.500s.png' ]" "replay-organism --snapshot --camera top"

# a finished run is left alone: its summary line, nothing rewritten
before=$(md5sum "$tmp/xor-a/fitness.csv" "$tmp/xor-a/summary.json")
"$evorof" run --resume "$tmp/xor-a" >"$tmp/done.out" 2>&1
check "[ $? -eq 0 ]" "resuming a finished run failed: $(cat "$tmp/done.out")"
check "[ \"\$(md5sum '$tmp/xor-a/fitness.csv' '$tmp/xor-a/summary.json')\" = \"\$before\" ]" \
  "resuming a finished run changed it"
check "tail -1 '$tmp/done.out' | grep -q '\"solved\"'" "resuming a finished run printed no summary"

# bad input: exit 2, one line naming the place
expect_error "no such run directory" "$evorof" run --resume "$tmp/none"
mkdir -p "$tmp/empty"
expect_error "no config.toml" "$evorof" run --resume "$tmp/empty"
stopped_early experiments/xor.toml 7 3 "$tmp/garbage" 10000
printf 'not json \001\377' >"$tmp/garbage/checkpoint.json"
expect_error "checkpoint.json" "$evorof" run --resume "$tmp/garbage"
stopped_early experiments/xor.toml 7 3 "$tmp/other" 10000
sed -i 's/^seed = 7$/seed = 8/' "$tmp/other/config.toml"
expect_error "seed" "$evorof" run --resume "$tmp/other"
expect_error "--resume" "$evorof" run experiments/xor.toml --resume "$tmp/xor-b"
# an on-line organism carries its world from one window to the next: no checkpoint
"$evorof" run experiments/caterpillar_cpg.toml --set stop.max_generations=2 \
  --set environment.mode='"on-line"' --out "$tmp/online" --quiet >/dev/null 2>&1
check "[ ! -e '$tmp/online/checkpoint.json' ]" "an on-line organism run wrote a checkpoint"
rm -f "$tmp/online/summary.json"
expect_error "checkpoint" "$evorof" run --resume "$tmp/online"

exit $fail
