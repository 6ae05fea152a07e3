#!/usr/bin/env bash
# evorof run / replay from the command line: run directory, summary line, determinism,
# progress line, errors (exit code 2, one line on stderr). Run from the repository root.
source "$(dirname "$0")/../../common/cli_test.sh"
json() { /usr/bin/python3 -c "import json,sys; d=json.loads(sys.stdin.read().strip().splitlines()[-1]); print($1)"; }

# XOR gets solved for a fixed seed within a budget
"$evorof" run experiments/xor.toml --seed 7 --out "$tmp/a" --quiet --set stop.max_evaluations=20000 \
  >"$tmp/a.out" 2>"$tmp/a.err"
rc=$?
check "[ $rc -eq 0 ]" "xor run exited $rc: $(cat "$tmp/a.err")"
check "[ ! -s '$tmp/a.err' ]" "--quiet still wrote to stderr: $(head -3 "$tmp/a.err")"
check "[ \"\$(json 'd[\"solved\"]' < '$tmp/a.out')\" = True ]" "xor not solved: $(tail -1 "$tmp/a.out")"
for key in evaluations generations solved best_fitness seed wall_time_s; do
  check "json 'd[\"$key\"]' < '$tmp/a.out' >/dev/null" "summary lacks $key"
done
check "[ \"\$(json 'd[\"seed\"]' < '$tmp/a.out')\" = 7 ]" "summary seed is not 7"
for f in config.toml fitness.csv summary.json log.txt best/island-0.genome best/champion.genome; do
  check "[ -s '$tmp/a/$f' ]" "run directory lacks $f"
done
evaluations=$(json 'd["evaluations"]' < "$tmp/a.out")
rows=$(($(wc -l < "$tmp/a/fitness.csv") - 1))
check "[ '$rows' = '$evaluations' ]" "fitness.csv has $rows rows, summary says $evaluations evaluations"
check "head -1 '$tmp/a/fitness.csv' | grep -qx 'evaluation,generation,island,individual,parents,fitness,genome_size'" \
  "fitness.csv header"
check "grep -q '^seed = 7' '$tmp/a/config.toml'" "config.toml does not hold the seed"
check "grep -q 'max_evaluations = 20000' '$tmp/a/config.toml'" "config.toml does not hold the --set value"
check "grep -q 'generation' '$tmp/a/log.txt'" "log.txt has no generation lines"
check "[ \"\$(/usr/bin/python3 -c 'import json; print(json.load(open(\"$tmp/a/summary.json\"))[\"evaluations\"])')\" = '$evaluations' ]" \
  "summary.json disagrees with the summary line"

# the resolved config reproduces the run; same seed, same fitness.csv
"$evorof" run "$tmp/a/config.toml" --out "$tmp/b" >"$tmp/b.out" 2>"$tmp/b.err"
check "[ \$? -eq 0 ]" "rerun from config.toml failed: $(cat "$tmp/b.err")"
check "[ \"\$(sha256sum < '$tmp/a/fitness.csv')\" = \"\$(sha256sum < '$tmp/b/fitness.csv')\" ]" \
  "same seed gave a different fitness.csv"
check "grep -q '^generation [0-9]* *evaluations [0-9]* *best .* mean .* eval/s' '$tmp/b.err'" \
  "no progress line on stderr: $(head -2 "$tmp/b.err")"
# a run of some seconds: its progress lines after the first show the time left
"$evorof" run experiments/xor.toml --seed 7 --out "$tmp/eta" --set stop.fitness_threshold=inf \
  --set stop.max_evaluations=100000 >/dev/null 2>"$tmp/eta.err"
check "grep -q ' eval/s  ETA [0-9]' '$tmp/eta.err'" "no ETA on a progress line: $(head -3 "$tmp/eta.err")"
check "! head -1 '$tmp/eta.err' | grep -q ETA" "an ETA on the first progress line: $(head -1 "$tmp/eta.err")"
"$evorof" run experiments/xor.toml --seed 8 --out "$tmp/c" --quiet >/dev/null 2>&1
check "[ \"\$(sha256sum < '$tmp/a/fitness.csv')\" != \"\$(sha256sum < '$tmp/c/fitness.csv')\" ]" \
  "another seed gave the same fitness.csv"

# in-process tasks with worker processes: the same fitness.csv as in one process
"$evorof" run experiments/xor.toml --seed 7 --out "$tmp/w3" --quiet --set stop.max_evaluations=20000 \
  --set environment.workers=3 >/dev/null 2>"$tmp/w3.err"
check "[ \$? -eq 0 ]" "xor with 3 workers failed: $(cat "$tmp/w3.err")"
check "[ \"\$(sha256sum < '$tmp/a/fitness.csv')\" = \"\$(sha256sum < '$tmp/w3/fitness.csv')\" ]" \
  "xor: fitness.csv differs between 1 and 3 worker processes"
# the workers end with the run without a word (no "interrupted" line from them)
check "! grep -q interrupted '$tmp/w3.err'" "workers wrote: $(cat "$tmp/w3.err")"

# replay the best genome on the four XOR inputs: it answers XOR
"$evorof" replay "$tmp/a/best/champion.genome" --inputs experiments/xor_inputs.csv >"$tmp/r.csv"
check "[ \$? -eq 0 ]" "replay failed"
check "[ \"\$(head -1 '$tmp/r.csv')\" = 'step,y0' ]" "replay header: $(head -1 "$tmp/r.csv")"
answers=$(/usr/bin/python3 -c "
import csv; rows=list(csv.DictReader(open('$tmp/r.csv'))); print(''.join('1' if float(r['y0'])>0.5 else '0' for r in rows))")
check "[ '$answers' = '0110' ]" "replayed XOR answers $answers"
"$evorof" replay "$tmp/a/best/champion.genome" --inputs experiments/xor_inputs.csv --out "$tmp/r2.csv"
check "cmp -s '$tmp/r.csv' '$tmp/r2.csv'" "replay --out differs from stdout"

# replaying a spiking controller also writes each neuron's spikes per step
"$evorof" run experiments/xor.toml --seed 3 --out "$tmp/snn" --quiet --set 'controller.type="snn"' \
  --set stop.max_evaluations=300 >/dev/null 2>&1
"$evorof" replay "$tmp/snn/best/island-0.genome" --inputs experiments/xor_inputs.csv >"$tmp/s.csv"
check "[ \$? -eq 0 ]" "snn replay failed"
spike_check=$(/usr/bin/python3 -c "
import csv
rows = list(csv.DictReader(open('$tmp/s.csv')))
cols = [c for c in rows[0] if c.startswith('spikes.n')]
genome = open('$tmp/snn/best/island-0.genome').read().split()
neurons = sum(1 for w in genome if w == 'neuron')
ok = len(rows) == 4 and len(cols) == neurons and all(int(r[c]) >= 0 for r in rows for c in cols)
print('ok' if ok else 'bad: %d rows, %d spike columns, %d neurons' % (len(rows), len(cols), neurons))")
check "[ '$spike_check' = ok ]" "snn replay spikes: $spike_check"

# the fitness plot of a run directory is a PNG
/usr/bin/python3 tools/plot_fitness "$tmp/a" --out "$tmp/fitness.png" >/dev/null
check "[ \$? -eq 0 ]" "plot_fitness failed"
check "[ \"\$(head -c 8 '$tmp/fitness.png' | od -An -tx1 | tr -d ' ')\" = 89504e470d0a1a0a ]" \
  "plot_fitness did not write a PNG"
# several runs (seeds): median and interquartile band
/usr/bin/python3 tools/plot_fitness "$tmp/a" "$tmp/snn" --out "$tmp/seeds.png" >/dev/null
check "[ \$? -eq 0 ] && [ -s '$tmp/seeds.png' ]" "plot_fitness of two runs failed"
/usr/bin/python3 tools/plot_fitness "$tmp/none" >/dev/null 2>&1
check "[ \$? -ne 0 ]" "plot_fitness accepted a missing run directory"

# user mistakes: exit code 2 and one line on stderr
expect_error "no/such.toml: no such file" "$evorof" run no/such.toml --out "$tmp/x"
# a directory given for the experiment file is said to be one
expect_error "experiments: is a directory, not a file" "$evorof" run experiments --out "$tmp/x"
# a newline or an escape sequence in a file name is shown, not printed: the error stays one line
expect_error 'no\x0Asuch\x1B[2J.toml: no such file' "$evorof" run "$(printf 'no\nsuch\033[2J.toml')" --out "$tmp/x"
expect_error "bad_syntax.toml:2" "$evorof" run tests/evorof/app/bad_syntax.toml --out "$tmp/x"
expect_error "unknown_key.toml:6: stop.max_generatoins: unknown key" \
  "$evorof" run tests/evorof/app/unknown_key.toml --out "$tmp/x"
expect_error "expected section.key=value" "$evorof" run experiments/xor.toml --set nonsense --out "$tmp/x"
expect_error "evolution.population: value 0 is out of range" \
  "$evorof" run experiments/xor.toml --set evolution.population=0 --out "$tmp/x"
expect_error "--set: evolution.populaton: unknown key (did you mean \`population\`?)" \
  "$evorof" run experiments/xor.toml --set evolution.populaton=10 --out "$tmp/x"
expect_error "--set: evolution.population: value 0 is out of range" \
  "$evorof" run experiments/xor.toml --set evolution.population=0 --out "$tmp/x"
expect_error "(did you mean \`--seed\`?)" "$evorof" run experiments/xor.toml --seeds 3

# --set switches a controller's network type: the other type's keys are ignored, with a note
"$evorof" run experiments/caterpillar_cpg.toml --set controller.network_type=ann \
  --set stop.max_generations=1 --out "$tmp/switched" --quiet >/dev/null 2>"$tmp/switched.err"
check "[ \$? -eq 0 ]" "switching the network type failed: $(cat "$tmp/switched.err")"
check "grep -q 'note: .*controller.network: ignored keys of another controller type than .ann.: dt_ms' '$tmp/switched.err'" \
  "no note on the ignored keys: $(cat "$tmp/switched.err")"
check "! grep -q dt_ms '$tmp/switched/config.toml'" "an ignored key is in the resolved config.toml"

# without --out: runs/<experiment>[-<morphology>]-seed<N>, then -2, -3: never a run replaced
repo=$PWD
mkdir -p "$tmp/cwd" && ln -s "$PWD/morphologies" "$PWD/models" "$tmp/cwd/"
for _ in 1 2; do
  (cd "$tmp/cwd" && "$evorof" run "$repo/experiments/xor.toml" --set stop.max_evaluations=50 \
    --quiet >/dev/null 2>&1)
done
(cd "$tmp/cwd" && "$evorof" run "$repo/experiments/caterpillar_cpg.toml" --set stop.max_generations=1 \
  --set environment.morphology='"morphologies/snake.urdf"' --quiet >/dev/null 2>&1)
check "[ \"\$(cd '$tmp/cwd/runs' && ls | tr '\\n' ' ')\" = 'caterpillar_cpg-snake-seed1 xor-seed1 xor-seed1-2 ' ]" \
  "default run directories: $(ls "$tmp/cwd/runs" | tr '\n' ' ')"
expect_error "no such file" "$evorof" replay no/such.genome --inputs experiments/xor_inputs.csv
expect_error "bad_inputs.csv:3: expected 2 values, got 3" \
  "$evorof" replay "$tmp/a/best/island-0.genome" --inputs tests/evorof/app/bad_inputs.csv

# a second run into a run directory refuses and changes nothing; --force replaces the run
expect_error "already holds a run: give --force to replace it or --resume $tmp/a to continue it" \
  "$evorof" run experiments/xor.toml --seed 8 --out "$tmp/a" --quiet
check "grep -q '\"seed\": 7' '$tmp/a/summary.json'" "the refused run changed summary.json"
"$evorof" run experiments/xor.toml --seed 8 --out "$tmp/a" --quiet --force \
  --set stop.max_evaluations=300 >/dev/null 2>"$tmp/force.err"
check "[ \$? -eq 0 ]" "--force run failed: $(cat "$tmp/force.err")"
check "grep -q '\"seed\": 8' '$tmp/a/summary.json'" "--force: summary.json is not the new run's"
check "[ ! -e '$tmp/a/best/champion.genome' ]" "--force left the first run's champion in best/"
check "! grep -q 'seed 7' '$tmp/a/log.txt'" "--force: log.txt still holds the first run"
expect_error "give no experiment file, --seed, --out, --set or --force" \
  "$evorof" run --resume "$tmp/a" --force
"$evorof" run experiments/xor.toml --seed -1 --out "$tmp/neg" >/dev/null 2>"$tmp/neg.err"
check "[ \$? -eq 2 ] && grep -q -- '--seed: must be an integer in \[0, 2^63 - 1\]' '$tmp/neg.err'" "--seed -1 was not refused"
check "[ \$(wc -l < '$tmp/neg.err') -eq 1 ]" "--seed -1: not one line on stderr"
check "[ ! -e '$tmp/neg' ]" "--seed -1 created a run directory"

# the log and the best so far are on disk while the run goes: kill -9 keeps them
"$evorof" run experiments/pole_double_nonmarkov.toml --seed 1 --out "$tmp/k" --quiet \
  --set stop.max_evaluations=100000000 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 40); do [ -s "$tmp/k/best/island-0.genome" ] && grep -q generation "$tmp/k/log.txt" 2>/dev/null && break; sleep 0.1; done
kill -9 $pid; wait $pid 2>/dev/null
check "[ -s '$tmp/k/best/island-0.genome' ]" "kill -9: best/ holds no genome"
check "grep -q 'generation' '$tmp/k/log.txt'" "kill -9: log.txt holds no generation line"

# replay: every write checked, non-finite outputs reported, an invalid only row is no header
expect_error "cannot write /dev/full: No space left on device" \
  "$evorof" replay "$tmp/w3/best/island-0.genome" --inputs experiments/xor_inputs.csv --out /dev/full
expect_error "cannot write stdout: No space left on device" sh -c \
  "'$evorof' replay '$tmp/w3/best/island-0.genome' --inputs experiments/xor_inputs.csv >/dev/full"
printf '0,0\n1e308,1e308\n' >"$tmp/huge.csv"
"$evorof" replay "$tmp/w3/best/island-0.genome" --inputs "$tmp/huge.csv" >"$tmp/huge.out" 2>"$tmp/huge.err"
check "[ \$? -eq 3 ]" "replay of non-finite outputs did not exit 3"
check "grep -qF 'huge.csv: step 1: non-finite output y0' '$tmp/huge.err'" \
  "replay: no line naming the non-finite output: $(cat "$tmp/huge.err")"
check "[ \$(wc -l < '$tmp/huge.out') -eq 2 ]" "replay: the rows before the non-finite output are lost"
printf '0,nan\n' >"$tmp/only.csv"
expect_error "only.csv:1: expected 2 finite numbers" \
  "$evorof" replay "$tmp/w3/best/island-0.genome" --inputs "$tmp/only.csv"

# a worker process killed by a signal: no bad input (exit 1), named with its signal, the run's
# summary records it
"$evorof" run experiments/pole_double_nonmarkov.toml --set environment.workers=2 \
  --set stop.max_evaluations=100000000 --set stop.fitness_threshold=1e300 \
  --set run.checkpoint_interval_s=0 --out "$tmp/killed" --quiet >/dev/null 2>"$tmp/killed.err" &
pid=$!
for _ in $(seq 1 500); do [ -s "$tmp/killed/checkpoint.json" ] && break; sleep 0.02; done
kill -9 "$(pgrep -P $pid | head -1)"
wait $pid
rc=$?
check "[ $rc -eq 1 ]" "a run whose worker was killed exited $rc, not 1: $(cat "$tmp/killed.err")"
check "[ \$(wc -l < '$tmp/killed.err') -eq 1 ] && grep -q 'worker process 0 ended early (killed by signal 9 (Killed))' '$tmp/killed.err'" \
  "a killed worker is not named with its signal: $(cat "$tmp/killed.err")"
check "grep -q 'killed by signal 9' '$tmp/killed/summary.json'" "summary.json does not record the killed worker"

# every window of an organism run diverges (diverging.urdf: a 1000 kg link driving a 0.1 g
# one): exit 3, one line, the summary written with best_fitness null
"$evorof" run experiments/caterpillar_cpg.toml --set "environment.morphology=\"tests/evorof/app/diverging.urdf\"" \
  --set stop.max_generations=2 --set 'run.log_level="error"' --out "$tmp/diverged" --quiet \
  >"$tmp/diverged.out" 2>"$tmp/diverged.err"
rc=$?
check "[ $rc -eq 3 ]" "a run whose every window diverged exited $rc, not 3"
check "grep -v '\[warning\]' '$tmp/diverged.err' | grep -q 'diverged: no evaluation gave a finite fitness: all 40 diverged'" \
  "no line saying every evaluation diverged: $(tail -1 "$tmp/diverged.err")"
check "grep -q '\"best_fitness\": null' '$tmp/diverged/summary.json'" "summary.json of the diverged run"

# stdout a pipe whose reader is gone: exit 2 "cannot write stdout: Broken pipe", not SIGPIPE
# (141), for evorof and robot3d alike
closed_pipe() { /usr/bin/python3 -c '
import os, subprocess, sys
r, w = os.pipe()
os.close(r)
p = subprocess.run(sys.argv[1:], stdout=w, stderr=subprocess.PIPE, text=True)
print(p.returncode, p.stderr.strip())' "$@"; }
for command in "$evorof replay $tmp/a/best/island-0.genome --inputs experiments/xor_inputs.csv" \
               "$bin/robot3d run morphologies/caterpillar.urdf --duration 0.01"; do
  result=$(closed_pipe $command)
  name=$(basename "${command%% *}")
  check "[ \"\$result\" = '2 $name: cannot write stdout: Broken pipe' ]" "$command to a closed pipe: $result"
done
exit $fail
