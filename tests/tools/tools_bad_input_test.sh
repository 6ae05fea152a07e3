#!/usr/bin/env bash
# every tool in tools/ answers bad input (a missing folder or file, a file that is not its
# format, a missing executable) with one line on stderr and exit code 2, never a traceback
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '\x00\xd0\xff binary\n' > "$tmp/binary"
fail=0
expect2() {
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -ne 2 ] || [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ] || [[ $err == *Traceback* ]]; then
    echo "FAIL: $* exited $rc with: $err"; fail=1
  fi
}
cd "$root"
expect2 tools/plot_fitness "$tmp/none"
expect2 tools/plot_hinges "$tmp/none"
mkdir "$tmp/run" && cp "$tmp/binary" "$tmp/run/fitness.csv" && cp "$tmp/binary" "$tmp/run/hinges.csv"
expect2 tools/plot_fitness "$tmp/run"
expect2 tools/plot_hinges "$tmp/run"
expect2 tools/plot_trajectory "$tmp/none.csv" --out "$tmp/x.png"
expect2 tools/plot_trajectory "$tmp/binary" --out "$tmp/x.png"
expect2 tools/plot_sweep "$tmp/none"
# a plot written to a full device: one line "No space left on device", exit 2 (savefig alone
# left the failed write unseen and exited 0)
mkdir "$tmp/good" && printf 'evaluation,generation,island,individual,parents,fitness,genome_size\n1,0,0,0,,1.5,3\n2,0,0,1,,2.5,3\n' >"$tmp/good/fitness.csv"
printf 'generation,evaluations,island,mean,best,best_ever\n0,2,0,2,2.5,2.5\n' >"$tmp/good/generations.csv"
tools/plot_fitness "$tmp/good" --out "$tmp/good.png" >/dev/null || { echo "FAIL: plot_fitness of a good run"; fail=1; }
expect2 tools/plot_fitness "$tmp/good" --out /dev/full
[[ $(tools/plot_fitness "$tmp/good" --out /dev/full 2>&1) == *"No space left on device"* ]] || { echo "FAIL: plot_fitness /dev/full: no reason"; fail=1; }
# the figure options of every plot tool (tools/figure_file.py): --dpi out of range or not a
# number, an extension that is no figure format, a folder that does not exist; nothing written
printf 't,m0_hinge.angle\n0,0.1\n0.1,0.2\n' >"$tmp/good/hinges.csv"
printf 't,com.x,com.y,com.z\n0,0,0,0\n0.1,0.1,0,0\n' >"$tmp/good.csv"
for plot in "tools/plot_fitness $tmp/good" "tools/plot_hinges $tmp/good" "tools/plot_trajectory $tmp/good.csv"; do
  for dpi in 0 19 1201 abc 7.5; do expect2 $plot --out "$tmp/figure.png" --dpi $dpi; done
  expect2 $plot --out "$tmp/figure.jpg"
  expect2 $plot --out "$tmp/none/figure.png"
  expect2 $plot --out "$tmp/figure.png" --dpi
  [ ! -e "$tmp/figure.png" ] && [ ! -e "$tmp/figure.jpg" ] || { echo "FAIL: $plot wrote a figure on bad input"; fail=1; }
done
mkdir "$tmp/sweep" && printf 'morphology,treatment,seed,best_fitness\na,base,1,0.5\n' >"$tmp/sweep/results.csv"
for bad in "--dpi 0" "--dpi 1201" "--dpi abc" "--format jpg" "--format" "--nope"; do expect2 tools/plot_sweep "$tmp/sweep" $bad; done
[ ! -e "$tmp/sweep/plots" ] || { echo "FAIL: plot_sweep wrote plots on bad input"; fail=1; }
[[ $(tools/plot_fitness "$tmp/good" --out "$tmp/good.png" --dpi 5000 2>&1) == "plot_fitness: --dpi 5000: expected a whole number from 20 to 1200" ]] || { echo "FAIL: plot_fitness --dpi 5000: message"; fail=1; }
expect2 tools/build_morphology "$tmp/none.txt"
expect2 tools/benchmark_scale --sizes x
expect2 tools/benchmark_scale --robot3d "$tmp/none/robot3d"
expect2 tools/benchmark_neuroevolution --evorof "$tmp/none/evorof" --seeds 1
expect2 tools/benchmark_neuroevolution --tasks nope
expect2 tools/benchmark_locomotion --experiments nope
expect2 tools/benchmark_locomotion --runner "$tmp/none/evorof" --seeds 1 --no-reference
expect2 tools/mpi_scaling "$tmp/none.toml"
expect2 tools/mpi_scaling experiments/xor.toml --ranks x
expect2 tools/evorof.sbatch nope
expect2 tools/evorof.sbatch run "$tmp/none.toml" "$tmp/run"
exit $fail
