#!/usr/bin/env bash
# evorof run under mpirun (docs/distributed.md): the run directory of N ranks is that of one
# process (fitness.csv, generations.csv, best/, config.toml, summary.json but its timings) for
# N = 1, 2, 3, islands spread over ranks and evaluations farmed out; the islands after
# migrations (checkpoint.json) are those of one process; a run whose rank is killed resumes
# (on another number of ranks) to the uninterrupted run's files; bad input is one line and
# exit code 2. Run from the repository root; $1 is build/bin, $2 EVOROF_MPI (ON or OFF).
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
check "grep -q 'over 3 ranks (islands)' '$tmp/xor-3/log-rank-2.txt'" "3 ranks: not by islands"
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
      --set stop.fitness_threshold=inf --set stop.max_generations=50 --set evolution.population=100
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

# bad input: one line from rank 0, exit code 2, as without mpirun
expect_error "value 0 is out of range" mpi 2 "$evorof" run experiments/xor.toml --out "$tmp/bad" \
  --set stop.max_evaluations=0
expect_error "already holds a run" mpi 2 "$evorof" run experiments/xor.toml --out "$tmp/xor"
exit $fail
