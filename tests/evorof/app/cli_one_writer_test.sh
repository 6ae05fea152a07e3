#!/usr/bin/env bash
# One writer per run directory (docs/run-directory.md, "One writer"): a second evorof run
# (--resume or --force) on a directory that a live run writes, or a second sweep on a sweep
# directory, is refused with exit 2 naming the holder's pid and changes nothing; the lock goes
# with the process (kill -9 too); a sweep's runs die with it, and a sweep re-run while another
# process writes one of its runs does not count that run. Run from the repository root; $1 is
# build/bin.
source "$(dirname "$0")/../../common/cli_test.sh"
# a run that goes on until it is stopped
endless=(--set stop.fitness_threshold=100 --set stop.max_evaluations=100000000
         --set run.checkpoint_interval_s=0 --quiet)
wait_for() { for _ in $(seq 1 500); do [ -s "$1" ] && return; sleep 0.02; done; }
# fitness.csv holds no NUL byte and its evaluations are 1, 2, 3, ... without a gap or a repeat
whole_rows() { /usr/bin/python3 -c "
import sys
data = open(sys.argv[1], 'rb').read()
assert b'\0' not in data, 'a NUL byte'
rows = data.decode().splitlines()[1:]
rows = rows[:-1] if rows and not data.endswith(b'\n') else rows
numbers = [int(r.split(',')[0]) for r in rows]
assert numbers == list(range(1, len(numbers) + 1)), 'evaluations out of order'" "$1"; }

# two writers on one run directory
"$evorof" run experiments/xor.toml "${endless[@]}" --out "$tmp/run" >/dev/null 2>&1 &
pid=$!
wait_for "$tmp/run/checkpoint.json"
check "[ \"\$(cat '$tmp/run/lock')\" = $pid ]" "the lock file does not hold the run's pid: $(cat "$tmp/run/lock")"
cp "$tmp/run/config.toml" "$tmp/config.before"
expect_error "$tmp/run: is being written by another process (pid $pid)" \
  "$evorof" run --resume "$tmp/run" --quiet
expect_error "$tmp/run: is being written by another process (pid $pid)" \
  "$evorof" run experiments/xor.toml --out "$tmp/run" --force --quiet
check "cmp -s '$tmp/run/config.toml' '$tmp/config.before' && [ ! -e '$tmp/run/summary.json' ]" \
  "a refused second writer changed the run directory"
check "kill -0 $pid" "the first run did not go on"
# the kernel frees the lock of a killed run: --resume continues it
kill -9 $pid
wait $pid 2>/dev/null
"$evorof" run --resume "$tmp/run" --quiet >/dev/null 2>"$tmp/resumed.err" &
pid=$!
sleep 1
check "kill -0 $pid" "--resume after kill -9 did not run: $(cat "$tmp/resumed.err")"
kill -TERM $pid
wait $pid
rc=$?
check "[ $rc -eq 143 ]" "the resumed run stopped by SIGTERM exited $rc: $(cat "$tmp/resumed.err")"
whole_rows "$tmp/run/fitness.csv" || check false "fitness.csv of the run written by turns is broken"

# a sweep: its directory has one sweep at a time, and its runs die with it
mkdir -p "$tmp/sweeps"
printf 'experiment = "%s"\nseeds = [1]\n[treatments.endless]\n"stop.fitness_threshold" = 100\n"stop.max_evaluations" = 100000000\n"run.checkpoint_interval_s" = 0\n' \
  "$PWD/experiments/xor.toml" >"$tmp/sweeps/endless.toml"
run_dir="$tmp/s/runs/base/endless/seed-1"
( setsid "$evorof" sweep "$tmp/sweeps/endless.toml" --out "$tmp/s" --quiet >/dev/null 2>&1 & echo $! >"$tmp/s.pid" )
wait_for "$run_dir/checkpoint.json"
sweep=$(cat "$tmp/s.pid")
expect_error "$tmp/s: is being written by another process (pid $sweep)" \
  "$evorof" sweep "$tmp/sweeps/endless.toml" --out "$tmp/s" --quiet
child=$(cat "$run_dir/lock")
check "kill -0 $child" "the sweep's run is not running"
kill -9 "$sweep"
for _ in $(seq 1 100); do kill -0 "$child" 2>/dev/null || break; sleep 0.02; done
check "! kill -0 $child 2>/dev/null" "the run of a sweep killed with kill -9 goes on"
# another process writes the run (an orphan): the sweep run again neither writes it nor counts it
"$evorof" run --resume "$run_dir" --quiet >/dev/null 2>&1 &
orphan=$!
sleep 0.5
expect_error "$run_dir: is being written by another process (pid $orphan)" \
  "$evorof" sweep "$tmp/sweeps/endless.toml" --out "$tmp/s" --quiet
check "[ ! -e '$tmp/s/results.csv' ]" "a sweep counted a run another process writes"
check "kill -0 $orphan" "the sweep stopped the other writer"
kill -TERM $orphan
wait $orphan 2>/dev/null
whole_rows "$run_dir/fitness.csv" || check false "fitness.csv of the sweep's run is broken"

# SIGTERM to the sweep alone (not its process group) reaches its run, which stops at the end
# of its generation; the sweep exits 143 and says how to continue
"$evorof" sweep "$tmp/sweeps/endless.toml" --out "$tmp/s" >/dev/null 2>"$tmp/term.err" &
sweep=$!
for _ in $(seq 1 500); do [ "$(cat "$run_dir/lock" 2>/dev/null)" != "$orphan" ] && kill -0 "$(cat "$run_dir/lock")" 2>/dev/null && break; sleep 0.02; done
child=$(cat "$run_dir/lock")
kill -TERM $sweep
wait $sweep
rc=$?
check "[ $rc -eq 143 ]" "a sweep stopped by SIGTERM exited $rc: $(tail -1 "$tmp/term.err")"
check "grep -q 'the same command continues the sweep' '$tmp/term.err'" "the stopped sweep does not say how to continue"
check "! kill -0 $child 2>/dev/null" "the run of a sweep stopped by SIGTERM goes on"
check "grep -q '\"interrupted\"' '$run_dir/summary.json'" "the sweep's run did not stop as interrupted"

exit $fail
