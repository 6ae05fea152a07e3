#!/usr/bin/env bash
# tools/pair_table: the treatment rows from hand-made summaries (medians, round trips, first
# round trips), the per-run rows, and bad input (exit 2, one line).
source "$(dirname "$0")/../common/cli_test.sh"
tool=tools/pair_table
summary() {  # DIR HARVESTS ROUND_TRIPS ROUND_TRIP_STARTS FIRST
  mkdir -p "$1"
  printf '{"harvests": %s, "round_trips": %s, "first_round_trip_evaluations": %s,
  "collisions_per_min": 2, "wall_time_s": 50,
  "replay": {"round_trip_starts": %s, "runs": [{"harvests": %s}]}}\n' \
    "$2" "$3" "$5" "$4" "$2" >"$1/summary.json"
}
summary "$tmp/s/runs/base/a/seed-1" 3 1 8 298
summary "$tmp/s/runs/base/a/seed-2" 1 0 2 null
summary "$tmp/s/runs/base/a/seed-3" 2 0 0 100
summary "$tmp/s/runs/base/b/seed-1" 0 0 0 null
out=$("$tool" "$tmp/s" --seeds)
check "[ $? -eq 0 ]" "pair_table exited non-zero"
# a: harvests 3, 1, 2 -> median 2; a round trip in the median start 1 of 3, in any start 2 of
# 3; first round trips 298 and 100 -> median 199
check "grep -qF '| a | 3 | 2 | 1/3 | 2/3 | 199 (2 of 3) |' <<<'$out'" "row a: $out"
check "grep -qF '| b | 1 | 0 | 0/1 | 0/1 | – (0 of 1) |' <<<'$out'" "row b: $out"
check "grep -qF '| a | seed-1 | 3 | 3 | 1 | 298 | 2 | 50 |' <<<'$out'" "run row: $out"
out=$("$tool" --runs "x=$tmp/s/runs/base/a/seed-1,$tmp/s/runs/base/b/seed-1")
check "grep -qF '| x | 2 | 1.5 | 1/2 | 1/2 | 298 (1 of 2) |' <<<'$out'" "--runs: $out"
expect_error "no runs/*/*/seed-*" "$tool" "$tmp/nothing"
mkdir -p "$tmp/bad" && echo '{"best_fitness": 1}' >"$tmp/bad/summary.json"
expect_error "not a finished coordinated_pair run" "$tool" --runs "y=$tmp/bad"
exit $fail
