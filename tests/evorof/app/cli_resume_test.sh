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
  for f in fitness.csv generations.csv config.toml $(cd "$1" && find best -type f | sort; ls windows.csv hinges.csv com.csv 2>/dev/null); do
    check "cmp -s '$1/$f' '$2/$f'" "$3: $f differs from the uninterrupted run's"
  done
  check "[ \"\$(cd '$1' && find best -type f | sort)\" = \"\$(cd '$2' && find best -type f | sort)\" ]" \
    "$3: best/ holds other files than the uninterrupted run's"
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

for case in "experiments/xor.toml 7 6 10000" "experiments/pole_double_markov.toml 3 40 100000" \
            "experiments/pole_double_markov_cma.toml 3 20 100000"; do
  set -- $case
  name=$(basename "$1" .toml)
  "$evorof" run "$1" --seed "$2" --out "$tmp/$name-a" --quiet --set run.checkpoint_interval_s=0 \
    >"$tmp/$name-a.out" 2>&1
  stopped_early "$1" "$2" "$3" "$tmp/$name-b" "$4"
  check "[ -s '$tmp/$name-b/checkpoint.json' ]" "$name: no checkpoint.json"
  # cma_es stopped in its exploitation phase: the search's state is in the island text
  [ "$name" = pole_double_markov_cma ] &&
    check "grep -q 'strategy [0-9]' '$tmp/$name-b/checkpoint.json'" "$name: no search state in the checkpoint"
  "$evorof" run --resume "$tmp/$name-b" --quiet >"$tmp/$name-b.out" 2>"$tmp/$name-b.err"
  rc=$?
  check "[ $rc -eq 0 ]" "$name: resume exited $rc: $(cat "$tmp/$name-b.err")"
  same_run "$tmp/$name-a" "$tmp/$name-b" "$name"
done

# waits (up to 12 s) until the run in $1 has checkpointed generation $2
wait_for_generation() {
  for _ in $(seq 1 600); do
    generation=$(/usr/bin/python3 -c "import json; print(json.load(open('$1/checkpoint.json'))['generation'])" 2>/dev/null)
    [ "${generation:-0}" -ge "$2" ] && return
    sleep 0.02
  done
}

# an organism run killed (kill -9) in the middle of a generation
cat=(experiments/caterpillar_cpg.toml --seed 4 --set stop.max_generations=30 --quiet
     --set run.checkpoint_interval_s=0)
"$evorof" run "${cat[@]}" --out "$tmp/cat-a" >/dev/null 2>&1
"$evorof" run "${cat[@]}" --out "$tmp/cat-b" >/dev/null 2>&1 &
pid=$!
wait_for_generation "$tmp/cat-b" 5
sleep 0.05
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
check "[ ! -e '$tmp/cat-b/summary.json' ]" "the organism run finished before it was killed"
check "[ -s '$tmp/cat-b/best/organism.json' ]" "a killed organism run has no best/organism.json"
"$evorof" run --resume "$tmp/cat-b" --quiet >"$tmp/cat-b.out" 2>"$tmp/cat-b.err"
rc=$?
check "[ $rc -eq 0 ]" "organism: resume exited $rc: $(cat "$tmp/cat-b.err")"
same_run "$tmp/cat-a" "$tmp/cat-b" "organism"
# Ctrl-C (SIGINT) stops the organism run at the end of a generation: exit 130, summary.json
# says "interrupted", and --resume continues it to the uninterrupted run's results
# (a background job of a script starts with SIGINT ignored: the run is started with it caught)
/usr/bin/python3 -c 'import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); os.execv(sys.argv[1], sys.argv[1:])' \
  "$evorof" run "${cat[@]}" --out "$tmp/cat-c" >/dev/null 2>"$tmp/cat-c.err" &
pid=$!
wait_for_generation "$tmp/cat-c" 5
kill -INT $pid 2>/dev/null
wait $pid
rc=$?
check "[ $rc -eq 130 ]" "an interrupted run exited $rc, not 130: $(tail -2 "$tmp/cat-c.err")"
check "grep -q '\"stop_reason\": *\"interrupted\"' '$tmp/cat-c/summary.json'" \
  "an interrupted run's summary.json does not say so: $(head -c 300 "$tmp/cat-c/summary.json")"
check "grep -q 'run --resume $tmp/cat-c' '$tmp/cat-c.err'" "an interrupted run does not say how to resume it"
"$evorof" run --resume "$tmp/cat-c" --quiet >"$tmp/cat-c.out" 2>"$tmp/cat-c.err"
rc=$?
check "[ $rc -eq 0 ]" "resuming an interrupted run exited $rc: $(cat "$tmp/cat-c.err")"
same_run "$tmp/cat-a" "$tmp/cat-c" "interrupted organism"
# SIGTERM (what batch systems send before the end of a job's time) and SIGHUP (the terminal
# closed) alike: exit 143 and 129, the summary written, fitness.csv ending with a whole row
for case in "TERM 143" "HUP 129"; do
  set -- $case
  "$evorof" run experiments/xor.toml --set stop.fitness_threshold=100 \
    --set stop.max_evaluations=100000000 --out "$tmp/sig$1" --quiet >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do [ -s "$tmp/sig$1/checkpoint.json" ] && break; sleep 0.02; done
  sleep 0.2
  kill -$1 $pid 2>/dev/null
  wait $pid
  rc=$?
  check "[ $rc -eq $2 ]" "a run ended by SIG$1 exited $rc, not $2"
  check "grep -q '\"interrupted\"' '$tmp/sig$1/summary.json'" "SIG$1: no summary.json saying interrupted"
  check "[ \"\$(tail -c 1 '$tmp/sig$1/fitness.csv' | od -An -c | tr -d ' ')\" = '\\n' ]" \
    "SIG$1: fitness.csv ends inside a row"
done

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
# every field of checkpoint.json checked against the run: one line naming the field
stopped_early experiments/xor.toml 7 3 "$tmp/fields" 10000
cp "$tmp/fields/checkpoint.json" "$tmp/checkpoint.good"
for edit in "best_island=99|best_island: must be an integer in [-1, 0], not 99" \
            "generation=-4|generation: must be an integer in" \
            "evaluations=1e300|evaluations: must be an integer" \
            "best_genome_size=-1|best_genome_size: must be an integer" \
            "best_fitness=\"x\"|best_fitness: must be a finite number or null" \
            "files={\"fitness.csv\": -3, \"generations.csv\": 0}|files: the length of fitness.csv" \
            "seed=-7|seed: must be an integer >= 0" \
            "evaluatons=5|evaluatons: unknown field (did you mean \`evaluations\`?)"; do
  /usr/bin/python3 -c "
import json, sys
j = json.load(open(sys.argv[1]))
key, value = sys.argv[2].split('=', 1)
j[key] = json.loads(value)
json.dump(j, open(sys.argv[1], 'w'))" "$tmp/fields/checkpoint.json" "${edit%%|*}"
  expect_error "checkpoint.json: ${edit#*|}" "$evorof" run --resume "$tmp/fields"
  cp "$tmp/checkpoint.good" "$tmp/fields/checkpoint.json"
done
# a genome of another shape in an island (an "inputs 2" edited to "inputs 3"): one line naming
# the islands, never a network stepped with the wrong number of inputs
/usr/bin/python3 -c "
import json, sys
j = json.load(open(sys.argv[1]))
assert 'inputs 2' in j['islands'][0], j['islands'][0][:300]
j['islands'][0] = j['islands'][0].replace('inputs 2', 'inputs 3', 1)
json.dump(j, open(sys.argv[1], 'w'))" "$tmp/fields/checkpoint.json"
expect_error "checkpoint.json: islands: a controller of 3 inputs and 1 outputs, the experiment" \
  "$evorof" run --resume "$tmp/fields"
cp "$tmp/checkpoint.good" "$tmp/fields/checkpoint.json"
"$evorof" run --resume "$tmp/fields" --quiet >/dev/null 2>"$tmp/fields.err"
check "[ \$? -eq 0 ]" "the checkpoint restored after the refused edits does not resume: $(cat "$tmp/fields.err")"
expect_error "--resume" "$evorof" run experiments/xor.toml --resume "$tmp/xor-b"
# an on-line organism carries its world from one window to the next: no checkpoint
"$evorof" run experiments/caterpillar_cpg.toml --set stop.max_generations=2 \
  --set environment.mode='"on-line"' --out "$tmp/online" --quiet >/dev/null 2>&1
check "[ ! -e '$tmp/online/checkpoint.json' ]" "an on-line organism run wrote a checkpoint"
rm -f "$tmp/online/summary.json"
expect_error "checkpoint" "$evorof" run --resume "$tmp/online"
# interrupted, such a run says it cannot be resumed (not how to resume it)
"$evorof" run experiments/caterpillar_cpg.toml --set stop.max_generations=1000 \
  --set environment.mode='"on-line"' --out "$tmp/online-term" --quiet >/dev/null 2>"$tmp/online-term.err" &
pid=$!
for _ in $(seq 1 600); do grep -q "generation 1:" "$tmp/online-term/log.txt" 2>/dev/null && break; sleep 0.02; done
kill -TERM $pid 2>/dev/null
wait $pid
rc=$?
check "[ $rc -eq 143 ]" "an on-line run ended by SIGTERM exited $rc, not 143"
check "grep -q 'cannot be resumed' '$tmp/online-term.err'" \
  "an interrupted on-line run does not say it cannot be resumed: $(tail -1 "$tmp/online-term.err")"

exit $fail
