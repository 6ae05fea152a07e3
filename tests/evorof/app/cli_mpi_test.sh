#!/usr/bin/env bash
# evorof run under mpirun (docs/distributed.md): the run directory of N ranks is that of one
# process (fitness.csv, generations.csv, best/, config.toml, summary.json but its timings) for
# N = 1, 2, 3, islands spread over ranks and evaluations farmed out; the islands after
# migrations (checkpoint.json) are those of one process; a run whose rank is killed resumes
# (on another number of ranks) to the uninterrupted run's files; bad input is one line and
# exit code 2; a sweep over 3 ranks is the sweep of one process and resumes alike;
# tools/evorof.sbatch outside Slurm. Run from the repository root; $1 is build/bin, $2
# EVOROF_MPI (ON or OFF).
# Exit code 77 (skipped) with a message when built without MPI or without mpirun.
if [ "${2:-OFF}" != ON ]; then
  echo "SKIPPED: evorof is built without MPI (-DEVOROF_MPI=OFF)"
  exit 77
fi
if ! command -v mpirun >/dev/null; then
  echo "SKIPPED: no mpirun (Debian package openmpi-bin; tools/setup installs it)"
  exit 77
fi
source "$(dirname "$0")/../../common/cli_test.sh"
[ "$(id -u)" -eq 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# N ranks on this machine, whatever its cores; no notices of the launcher's own
mpi() { local n=$1; shift; mpirun -q --oversubscribe -np "$n" "$@"; }
untimed() { /usr/bin/python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
for k in ('wall_time_s', 'tick_time_us', 'ticks'): d.pop(k, None)
print(json.dumps(d, sort_keys=True))" "$1"; }
same_run() {  # $1 one process, $2 over ranks, $3 name
  check "[ -s '$2/summary.json' ]" "$3: no summary.json"
  for f in fitness.csv generations.csv config.toml $(cd "$1" && ls best/*); do
    check "cmp -s '$1/$f' '$2/$f'" "$3: $f differs from the one-process run's"
  done
  check "[ \"\$(untimed '$1/summary.json')\" = \"\$(untimed '$2/summary.json')\" ]" \
    "$3: summary.json differs: $(untimed "$2/summary.json" | head -c 300)"
}

# xor on 4 islands with ring migration every 2 generations: 1, 2 and 3 ranks owning islands,
# and 3 ranks farming evaluations out
xor=(experiments/xor.toml --seed 3 --set evolution.islands=4 --set evolution.migration_interval=2
     --quiet --force)
"$evorof" run "${xor[@]}" --out "$tmp/xor" >/dev/null
for n in 1 2 3; do
  mpi $n "$evorof" run "${xor[@]}" --out "$tmp/xor-$n" >"$tmp/xor-$n.out" 2>&1
  check "[ $? -eq 0 ]" "xor on $n ranks failed: $(tail -3 "$tmp/xor-$n.out")"
  same_run "$tmp/xor" "$tmp/xor-$n" "xor on $n ranks"
done
check "[ -s '$tmp/xor-3/log-rank-1.txt' ] && [ -s '$tmp/xor-3/log-rank-2.txt' ]" \
  "no log-rank-1.txt and log-rank-2.txt"
check "grep -q 'islands over 3 ranks: this rank owns island 3' '$tmp/xor-3/log-rank-2.txt'" "3 ranks: not by islands"
# --force on 2 ranks clears the logs of the earlier run's ranks
mpi 2 "$evorof" run "${xor[@]}" --out "$tmp/xor-3" >/dev/null 2>&1
check "[ ! -e '$tmp/xor-3/log-rank-2.txt' ] && [ -s '$tmp/xor-3/log-rank-1.txt' ]" \
  "--force left log-rank-2.txt of the run on 3 ranks"
check "[ \$(wc -l < '$tmp/xor-3.out') -eq 1 ]" "3 ranks printed more than the summary line"
mpi 3 "$evorof" run "${xor[@]}" --out "$tmp/xor-farm" --set run.distribution='"evaluations"' \
  >/dev/null 2>&1
sed -i 's/^distribution = .evaluations.$/distribution = '"'"'auto'"'"'/' "$tmp/xor-farm/config.toml"
same_run "$tmp/xor" "$tmp/xor-farm" "xor farmed out to 3 ranks"
check "grep -q 'over 3 ranks (evaluations)' '$tmp/xor-farm/log.txt'" "farming: not by evaluations"

# one island (fewer islands than ranks: evaluations farmed out) on a pole task
pole=(experiments/pole_single.toml --seed 2 --quiet --force)
"$evorof" run "${pole[@]}" --out "$tmp/pole" >/dev/null
mpi 2 "$evorof" run "${pole[@]}" --out "$tmp/pole-2" >/dev/null 2>&1
same_run "$tmp/pole" "$tmp/pole-2" "pole_single on 2 ranks"
# an external environment: each rank starts its own processes for its islands
ext=(tests/evorof/wrapper/external.toml --quiet --force)
"$evorof" run "${ext[@]}" --out "$tmp/ext" >/dev/null
mpi 2 "$evorof" run "${ext[@]}" --out "$tmp/ext-2" >/dev/null 2>&1
same_run "$tmp/ext" "$tmp/ext-2" "an external environment on 2 ranks"
# beyond 4 ranks, rank 0 only hands out episodes
mpi 5 "$evorof" run "${pole[@]}" --out "$tmp/pole-5" >/dev/null 2>&1
same_run "$tmp/pole" "$tmp/pole-5" "pole_single on 5 ranks"
check "grep -q ': [0-9]* batches, 0 episodes evaluated here' '$tmp/pole-5/log.txt'" \
  "5 ranks: rank 0 evaluated episodes"

# migrations: the islands after every generation's migration, in checkpoint.json, are those of
# one process, for each topology; the last checkpoint follows 4 migrations
for topology in ring random full; do
  m=("${xor[@]}" --set evolution.migration_interval=1 --set stop.max_generations=5
     --set stop.fitness_threshold=inf --set run.checkpoint_interval_s=0
     --set evolution.migration_topology="\"$topology\"")
  "$evorof" run "${m[@]}" --out "$tmp/m-$topology" >/dev/null
  mpi 3 "$evorof" run "${m[@]}" --out "$tmp/m-$topology-3" >/dev/null 2>&1
  check "cmp -s '$tmp/m-$topology/checkpoint.json' '$tmp/m-$topology-3/checkpoint.json'" \
    "$topology migration: the islands over 3 ranks differ from one process's"
  check "[ \$(grep -c 'migrant(s) from every island ($topology)' '$tmp/m-$topology-3/log.txt') -eq 4 ]" \
    "$topology migration: not 4 migrations in the log"
  same_run "$tmp/m-$topology" "$tmp/m-$topology-3" "$topology migration"
done
check "! cmp -s '$tmp/m-ring/fitness.csv' '$tmp/m-random/fitness.csv'" \
  "random migration gives the ring's fitness.csv"

# a rank killed in the middle of the run: the job ends, naming it; the run resumes on 3 ranks
# to the files of the uninterrupted one-process run
long=(experiments/xor.toml --seed 5 --set evolution.islands=4 --set evolution.migration_interval=1
      --set stop.fitness_threshold=inf --set stop.max_generations=30 --set evolution.population=100
      --set run.checkpoint_interval_s=0 --quiet --force)
"$evorof" run "${long[@]}" --out "$tmp/long" >/dev/null
mpirun --oversubscribe -np 2 "$evorof" run "${long[@]}" --out "$tmp/killed" \
  >"$tmp/killed.out" 2>"$tmp/killed.err" &
job=$!
pid=""
for _ in $(seq 1 500); do
  generation=$(/usr/bin/python3 -c "import json; print(json.load(open('$tmp/killed/checkpoint.json'))['generation'])" 2>/dev/null)
  pid=$(grep -o 'pid [0-9]*' "$tmp/killed/log-rank-1.txt" 2>/dev/null | head -1 | cut -d' ' -f2)
  [ "${generation:-0}" -ge 5 ] && [ -n "$pid" ] && break
  sleep 0.02
done
kill -9 "$pid" 2>/dev/null
wait $job
rc=$?
check "[ $rc -ne 0 ]" "the job of a killed rank exited 0"
check "[ ! -e '$tmp/killed/summary.json' ]" "the run finished before its rank was killed"
check "grep -q 'rank 1' '$tmp/killed.err'" "the job's end names no rank: $(cat "$tmp/killed.err")"
check "grep -q -- '--resume $tmp/killed' '$tmp/killed.err'" \
  "the job's end does not say how to resume: $(cat "$tmp/killed.err")"
mpi 3 "$evorof" run --resume "$tmp/killed" --quiet >"$tmp/resumed.out" 2>&1
check "[ $? -eq 0 ]" "resume on 3 ranks failed: $(tail -3 "$tmp/resumed.out")"
same_run "$tmp/long" "$tmp/killed" "killed and resumed"

# a sweep over 3 ranks: every run and the results are those of the sweep in one process, and
# it resumes as one does (a finished sweep skips every run; another seed runs alone)
mkdir -p "$tmp/sweeps"
cat >"$tmp/sweeps/xor.toml" <<TOML
experiment = "$PWD/experiments/xor.toml"
seeds = { from = 1, to = 2 }
[treatments.small]
"evolution.population" = 10
[treatments.large.evolution]
population = 30
TOML
untimed_csv() { /usr/bin/python3 -c "
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
k = rows[0].index('wall_time_s')
for r in rows: print(','.join(c for i, c in enumerate(r) if i != k))" "$1"; }
"$evorof" sweep "$tmp/sweeps/xor.toml" --out "$tmp/sweep" --quiet >/dev/null 2>&1
mpi 3 "$evorof" sweep "$tmp/sweeps/xor.toml" --out "$tmp/sweep-3" >"$tmp/sweep-3.out" 2>"$tmp/sweep-3.err"
check "[ $? -eq 0 ]" "the sweep on 3 ranks failed: $(tail -3 "$tmp/sweep-3.err")"
check "[ \"\$(untimed_csv '$tmp/sweep/results.csv')\" = \"\$(untimed_csv '$tmp/sweep-3/results.csv')\" ]" \
  "results.csv of the sweep on 3 ranks differs"
for f in stats.csv stats_treatments.csv; do
  check "cmp -s '$tmp/sweep/$f' '$tmp/sweep-3/$f'" "$f of the sweep on 3 ranks differs"
done
for run in small/seed-1 large/seed-2; do
  same_run "$tmp/sweep/runs/base/$run" "$tmp/sweep-3/runs/base/$run" "sweep run $run"
done
check "[ \$(wc -l < '$tmp/sweep-3.out') -eq 1 ] && tail -1 '$tmp/sweep-3.out' | grep -q '\"runs\":4'" \
  "the sweep on 3 ranks printed: $(cat "$tmp/sweep-3.out")"
check "! grep -q 'running' '$tmp/sweep-3.err' || [ \$(grep -c 'runs done' '$tmp/sweep-3.err') -le 3 ]" \
  "progress lines from every rank: $(cat "$tmp/sweep-3.err")"
mpi 2 "$evorof" sweep "$tmp/sweeps/xor.toml" --out "$tmp/sweep-3" --quiet >"$tmp/again.out" 2>&1
check "tail -1 '$tmp/again.out' | grep -q '\"skipped\":4'" "a finished sweep ran again: $(tail -1 "$tmp/again.out")"
sed 's/to = 2/to = 3/' "$tmp/sweeps/xor.toml" >"$tmp/sweeps/xor3.toml"
mpi 2 "$evorof" sweep "$tmp/sweeps/xor3.toml" --out "$tmp/sweep-3" --quiet >"$tmp/more.out" 2>&1
check "tail -1 '$tmp/more.out' | grep -q '\"runs\":6,.*\"skipped\":4'" "adding a seed: $(tail -1 "$tmp/more.out")"
"$evorof" run experiments/xor.toml --seed 3 --set evolution.population=30 --out "$tmp/seed3" --quiet \
  >/dev/null
same_run "$tmp/seed3" "$tmp/sweep-3/runs/base/large/seed-3" "the added sweep run"

# tools/evorof.sbatch outside Slurm: this machine's ranks; its bad input
EVOROF="$evorof" EVOROF_RANKS=2 tools/evorof.sbatch run experiments/xor.toml "$tmp/sbatch" \
  "${xor[@]:1}" >/dev/null 2>&1
same_run "$tmp/xor" "$tmp/sbatch" "tools/evorof.sbatch run"
expect_error "expected run, resume or sweep" env EVOROF="$evorof" tools/evorof.sbatch nope
expect_error "no such experiment file" env EVOROF="$evorof" tools/evorof.sbatch run none.toml x

# bad input: one line from rank 0, exit code 2, as without mpirun
expect_error "value 0 is out of range" mpi 2 "$evorof" run experiments/xor.toml --out "$tmp/bad" \
  --set stop.max_evaluations=0
expect_error "already holds a run" mpi 2 "$evorof" run experiments/xor.toml --out "$tmp/xor"
expect_error "carry on from one another" mpi 2 "$evorof" run experiments/collision_avoidance.toml \
  --out "$tmp/online"
# a morphology's warning once per job, not once per rank: every rank loads it, rank 0 says it
sed '0,/<link name=/s//<frame name="f"\/><link name=/' morphologies/snake.urdf >"$tmp/snake_frame.urdf"
mpi 2 "$evorof" run experiments/caterpillar_cpg.toml --out "$tmp/warned" --quiet \
  --set environment.morphology="$tmp/snake_frame.urdf" --set stop.max_evaluations=0 \
  >/dev/null 2>"$tmp/warned.err"
check "[ \$(grep -c 'unknown element <frame>' '$tmp/warned.err') -eq 1 ]" \
  "a URDF warning under 2 ranks: $(cat "$tmp/warned.err")"
exit $fail
