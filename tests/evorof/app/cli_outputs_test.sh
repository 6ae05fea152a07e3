#!/usr/bin/env bash
# No output of an evorof command overwrites one of its inputs (by path, symbolic link or hard
# link), and no two of its outputs are one file: exit 2, one line naming the flag, the input
# unchanged. Run from the repository root; $1 is build/bin.
source "$(dirname "$0")/../../common/cli_test.sh"
# expect_kept FILE FLAG INPUT COMMAND...: refused naming FLAG and INPUT, and FILE is as it was
expect_kept() {
  local file=$1 flag=$2 input=$3; shift 3
  cp "$file" "$tmp/kept"
  expect_error "is the input file $input: it would be overwritten" "$@"
  check "grep -qF -- 'command line: $flag: ' '$tmp/e.err'" "'$*' does not name $flag: $(cat "$tmp/e.err")"
  check "cmp -s '$file' '$tmp/kept'" "'$*' changed $file"
}

# evorof replay: the genome and the inputs
"$evorof" run experiments/xor.toml --out "$tmp/xor" --quiet >/dev/null 2>&1
genome=$tmp/xor/best/island-0.genome
cp experiments/xor_inputs.csv "$tmp/in.csv"
ln -s "$genome" "$tmp/genome-link"
ln "$genome" "$tmp/genome-hard"
replay=("$evorof" replay "$genome" --inputs "$tmp/in.csv")
expect_kept "$genome" --out "$genome" "${replay[@]}" --out "$genome"
expect_kept "$tmp/in.csv" --out "$tmp/in.csv" "${replay[@]}" --out "$tmp/in.csv"
expect_kept "$genome" --out "$genome" "${replay[@]}" --out "$tmp/genome-link"
expect_kept "$genome" --out "$genome" "${replay[@]}" --out "$tmp/genome-hard"
"${replay[@]}" --out "$tmp/out.csv"
check "[ \$? -eq 0 ] && [ -s '$tmp/out.csv' ]" "replay --out to a new file failed"

# evorof replay-organism: the organism file, the run's summary, the morphology; two outputs
"$evorof" run experiments/caterpillar_cpg.toml --set stop.max_generations=1 --out "$tmp/cat" \
  --quiet >/dev/null 2>&1
organism=$tmp/cat/best/organism.json
expect_kept "$organism" --csv "$organism" \
  "$evorof" replay-organism "$tmp/cat" --csv "$organism"
expect_kept "$tmp/cat/summary.json" --csv "$tmp/cat/summary.json" \
  "$evorof" replay-organism "$tmp/cat" --csv "$tmp/cat/summary.json"
expect_kept morphologies/caterpillar.urdf --filmstrip "morphologies/caterpillar.urdf" \
  "$evorof" replay-organism "$tmp/cat" --filmstrip morphologies/caterpillar.urdf
expect_error "is also the file of --filmstrip: one output would replace the other" \
  "$evorof" replay-organism "$tmp/cat" --filmstrip "$tmp/x.png" --csv "$tmp/./x.png"
check "grep -qF -- 'command line: --csv: ' '$tmp/e.err'" "two outputs: --csv not named: $(cat "$tmp/e.err")"
check "[ ! -e '$tmp/x.png' ]" "a refused replay-organism wrote its output"

# evorof replay-run: the run's configuration, its genomes, the arena its configuration names
"$evorof" run experiments/collision_avoidance.toml --set stop.max_generations=1 --out "$tmp/ca" \
  --quiet >/dev/null 2>&1
expect_kept "$tmp/ca/config.toml" --csv "$tmp/ca/config.toml" \
  "$evorof" replay-run "$tmp/ca" --csv "$tmp/ca/config.toml" --duration 1
expect_kept "$tmp/ca/best/island-0.genome" --csv "$tmp/ca/best/island-0.genome" \
  "$evorof" replay-run "$tmp/ca" --csv "$tmp/ca/best/island-0.genome" --duration 1
arena=$(sed -n "s/^arena = '\(.*\)'$/\1/p" "$tmp/ca/config.toml")
expect_kept "$arena" --csv "$arena" \
  "$evorof" replay-run "$tmp/ca" --csv "$arena" --duration 1

# evorof sweep: its files in --out are not the sweep file
mkdir -p "$tmp/s"
printf 'experiment = "%s"\nseeds = [1]\n' "$PWD/experiments/xor.toml" >"$tmp/s/report.md"
expect_kept "$tmp/s/report.md" --out "$tmp/s/report.md" \
  "$evorof" sweep "$tmp/s/report.md" --out "$tmp/s" --quiet

exit $fail
