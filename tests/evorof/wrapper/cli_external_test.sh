#!/usr/bin/env bash
# evorof run with an external environment: same seed -> same fitness.csv with 1 or 3
# worker processes; a protocol violation stops the run with exit 2 and one stderr line
# naming the command and the line, and the evaluations done so far are kept.
source "$(dirname "$0")/../../common/cli_test.sh"
exp=tests/evorof/wrapper/external.toml

"$evorof" run $exp --seed 4 --out "$tmp/w1" --quiet >"$tmp/w1.out" 2>"$tmp/w1.err"
check "[ \$? -eq 0 ]" "workers=1 run failed: $(cat "$tmp/w1.err")"
"$evorof" run $exp --seed 4 --out "$tmp/w3" --quiet --set environment.workers=3 >"$tmp/w3.out" 2>"$tmp/w3.err"
check "[ \$? -eq 0 ]" "workers=3 run failed: $(cat "$tmp/w3.err")"
check "[ \$(wc -l < '$tmp/w1/fitness.csv') -gt 100 ]" "too few rows in fitness.csv"
check "[ \"\$(sha256sum < '$tmp/w1/fitness.csv')\" = \"\$(sha256sum < '$tmp/w3/fitness.csv')\" ]" \
  "fitness.csv differs between 1 and 3 workers"
check "grep -q 'workers = 3' '$tmp/w3/config.toml'" "config.toml lacks workers = 3"

# the 40th episode of a worker gets a garbage line
"$evorof" run $exp --seed 4 --out "$tmp/bad" --quiet \
  --set 'environment.command=/usr/bin/python3 tests/evorof/wrapper/env_target.py --bad-line-after 40' \
  >"$tmp/bad.out" 2>"$tmp/bad.err"
rc=$?
check "[ $rc -eq 2 ]" "protocol violation exited $rc, expected 2"
check "[ \$(wc -l < '$tmp/bad.err') -eq 1 ]" "expected one stderr line, got: $(cat "$tmp/bad.err")"
check "grep -qF \"external command '/usr/bin/python3 tests/evorof/wrapper/env_target.py --bad-line-after 40'\" '$tmp/bad.err'" \
  "error does not name the command: $(cat "$tmp/bad.err")"
check "grep -qF \"line 'obs \" '$tmp/bad.err' && grep -qF zebra '$tmp/bad.err'" "error does not show the line"
rows=$(($(wc -l < "$tmp/bad/fitness.csv") - 1))
check "[ $rows -eq 39 ]" "expected the 39 finished evaluations in fitness.csv, found $rows"
check "grep -q '\"stop_reason\": \"error\"' '$tmp/bad/summary.json'" "summary.json does not record the error"

# a worker that dies, with 3 workers
"$evorof" run $exp --seed 4 --out "$tmp/die" --quiet --set environment.workers=3 \
  --set 'environment.command=/usr/bin/python3 tests/evorof/wrapper/env_target.py --die-after 10' \
  >/dev/null 2>"$tmp/die.err"
rc=$?
check "[ $rc -eq 2 ]" "dying worker exited $rc, expected 2"
check "grep -q 'ended early (exit status 3)' '$tmp/die.err'" "no early-exit error: $(cat "$tmp/die.err")"

# invalid UTF-8 on a protocol line: bad input naming the line (escaped), and a summary.json
printf 'obs 1 \377\n' >"$tmp/utf8.txt"
expect_error "invalid UTF-8 at byte 7 of the line" \
  "$evorof" run $exp --seed 4 --out "$tmp/utf8" --quiet \
  --set "environment.command=echo env 2 1; read request; cat $tmp/utf8.txt; sleep 5"
check "grep -qF 'obs 1 \\xFF' '$tmp/e.err'" "invalid UTF-8: the line is not shown escaped: $(cat "$tmp/e.err")"
check "grep -q '\"stop_reason\": \"error\"' '$tmp/utf8/summary.json'" "invalid UTF-8: no summary.json"
# a count out of range is named as the one it is
expect_error "is not a count (0 <= n_inputs <= 50000, 1 <= n_outputs <= 50000)" \
  "$evorof" run $exp --seed 4 --out "$tmp/big" --quiet --set "environment.command=echo env 100000000 1; sleep 5"
check "grep -qF \"n_inputs '100000000'\" '$tmp/e.err'" "env 100000000 1 does not blame n_inputs: $(cat "$tmp/e.err")"
expect_error "is not a count" \
  "$evorof" run $exp --seed 4 --out "$tmp/zero" --quiet --set "environment.command=echo env 2 0; sleep 5"
check "grep -qF \"n_outputs '0'\" '$tmp/e.err'" "env 2 0 does not blame n_outputs: $(cat "$tmp/e.err")"

# an episode that never ends: bounded in steps and in wall time, one line naming the bound
env_cmd='/usr/bin/python3 tests/evorof/wrapper/env_target.py'
expect_error "the episode did not end within 1000 steps (environment.max_episode_steps)" \
  "$evorof" run $exp --seed 4 --out "$tmp/endless" --quiet --set environment.max_episode_steps=1000 \
  --set "environment.command=$env_cmd --endless-after 5"
check "grep -qF \"external command '$env_cmd --endless-after 5'\" '$tmp/e.err'" "the endless episode's environment is not named"
rows=$(($(wc -l < "$tmp/endless/fitness.csv") - 1))
check "[ $rows -eq 4 ]" "expected the 4 finished evaluations before the endless episode, found $rows"
start=$(date +%s%3N)
expect_error "the episode did not end within 0.5 s (environment.max_episode_s)" \
  "$evorof" run $exp --seed 4 --out "$tmp/endless-s" --quiet --set environment.max_episode_s=0.5 \
  --set "environment.command=$env_cmd --endless-after 5"
check "[ \$((\$(date +%s%3N) - start)) -lt 5000 ]" "max_episode_s=0.5 took more than 5 s"
# SIGTERM during an episode that does not end stops the run at once (interrupted, exit 143);
# --resume then ends as the uninterrupted run. The flag makes the 50th and later episodes
# endless (the uninterrupted run, without it, ends), so the run is caught mid-way however
# fast the machine.
resumable=(--seed 4 --quiet --set run.checkpoint_interval_s=0
           --set "environment.command=$env_cmd --endless-after 50 --endless-while $tmp/endless.flag")
"$evorof" run $exp "${resumable[@]}" --out "$tmp/term-a" >/dev/null 2>&1
touch "$tmp/endless.flag"
"$evorof" run $exp "${resumable[@]}" --out "$tmp/term-b" >/dev/null 2>"$tmp/term-b.err" &
pid=$!
for _ in $(seq 1 500); do [ "$(wc -l < "$tmp/term-b/fitness.csv" 2>/dev/null || echo 0)" -gt 45 ] && break; sleep 0.02; done
sleep 1
start=$(date +%s%3N)
kill -TERM $pid
wait $pid
rc=$?
check "[ $rc -eq 143 ]" "SIGTERM during an endless episode exited $rc, not 143: $(tail -1 "$tmp/term-b.err")"
check "[ \$((\$(date +%s%3N) - start)) -lt 3000 ]" "SIGTERM during an endless episode took more than 3 s"
check "grep -q '\"stop_reason\": \"interrupted\"' '$tmp/term-b/summary.json'" "the run stopped by SIGTERM does not say interrupted"
rm -f "$tmp/endless.flag"
"$evorof" run --resume "$tmp/term-b" --quiet >/dev/null 2>"$tmp/term-b.err"
check "[ \$? -eq 0 ]" "resuming the interrupted run failed: $(cat "$tmp/term-b.err")"
check "cmp -s '$tmp/term-a/fitness.csv' '$tmp/term-b/fitness.csv'" "the resumed run's fitness.csv differs"
exit $fail
