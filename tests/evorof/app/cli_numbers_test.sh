#!/usr/bin/env bash
# Numbers on the command line range-checked where they are read: a duration, a count or a
# seed that would overflow (wrap, saturate) is exit 2 with one line naming the flag and the
# range, never a run of another length or seed. Run from the repository root; $1 is build/bin.
source "$(dirname "$0")/../../common/cli_test.sh"

"$evorof" run experiments/caterpillar_cpg.toml --set stop.max_generations=1 --out "$tmp/cat" \
  --quiet >/dev/null 2>&1
# 1.08e7 s are 2,160,000,000 ticks of 5 ms: beyond an int, once reported and none simulated
for duration in 1.08e7 1e17 1e300; do
  expect_error "--duration: must be at most 5e+05 s (100000000 control ticks of 0.005 s)" \
    "$evorof" replay-organism "$tmp/cat" --duration $duration
done
"$evorof" replay-organism "$tmp/cat" --duration 2 >"$tmp/two.out"
check "grep -q '\"ticks\":400' '$tmp/two.out'" "replay-organism --duration 2: $(tail -c 200 "$tmp/two.out")"

"$evorof" run experiments/collision_avoidance.toml --set stop.max_generations=1 --out "$tmp/ca" \
  --quiet >/dev/null 2>&1
expect_error "--starts: must be in [1, 10000]" "$evorof" replay-run "$tmp/ca" --starts 1000000000
expect_error "--duration: must be a time in (0, 36000] s" "$evorof" replay-run "$tmp/ca" --duration 1e300
expect_error "--duration: must be a time in (0, 36000] s" "$evorof" replay-run "$tmp/ca" --duration 36001

# seeds: [0, 2^63 - 1], as [run] seed; CLI11 would saturate 999...9 to 2^64 - 1
for seed in 99999999999999999999999 18446744073709551615 9223372036854775808; do
  expect_error "--seed: must be an integer in [0, 2^63 - 1]" \
    "$evorof" run experiments/xor.toml --seed $seed --out "$tmp/seed" --quiet
  expect_error "--seed: must be an integer in [0, 2^63 - 1]" "$evorof" replay-run "$tmp/ca" --seed $seed
done
check "[ ! -e '$tmp/seed' ]" "a refused --seed made a run directory"
"$evorof" run experiments/xor.toml --seed 9223372036854775807 --out "$tmp/max" --quiet >"$tmp/max.out" 2>&1
check "tail -1 '$tmp/max.out' | grep -q '\"seed\":9223372036854775807'" "--seed 2^63 - 1: $(tail -c 200 "$tmp/max.out")"

exit $fail
