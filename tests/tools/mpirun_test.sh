#!/usr/bin/env bash
# tools/mpirun adds what OpenMPI needs only when it is needed: --oversubscribe for more ranks
# than this machine's cores (not when a host is named, inside an allocation, or for a flag of
# the program), the allow-root variables as root only; the arguments go on as given; another
# MPI gets them alone; no mpirun is one line and exit code 2. A stand-in mpirun on PATH
# prints what it was given.
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
mkdir "$tmp/bin"
cat >"$tmp/bin/mpirun" <<'EOF'
#!/usr/bin/env bash
if [ "$1" = --version ]; then echo "mpirun (${FAKE_MPI:-Open MPI}) 4.1.4"; exit 0; fi
echo "args: $*"
echo "root: ${OMPI_ALLOW_RUN_AS_ROOT:-}${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-}"
EOF
chmod +x "$tmp/bin/mpirun"
cores=$(lscpu -p=core,socket 2>/dev/null | grep -v '^#' | sort -u | wc -l)
[ "$cores" -ge 1 ] || cores=$(nproc)
more=$((cores + 1))
wrapper() { env -u SLURM_JOB_ID -u PBS_JOBID PATH="$tmp/bin:$PATH" "$root/tools/mpirun" "$@"; }
expect() {  # $1 the args line mpirun must get, then the wrapper's arguments
  local want=$1 got; shift
  got=$(wrapper "$@" | head -1)
  [ "$got" = "args: $want" ] || { echo "FAIL: tools/mpirun $*: mpirun got '$got', not '$want'"; fail=1; }
}
expect "-np $cores true" -np "$cores" true
expect "--oversubscribe -np $more true" -np "$more" true
expect "--oversubscribe -q -n $more true -np 1" -q -n "$more" true -np 1
expect "-np 1 env -np $more" -np 1 env -np "$more"      # the program's own -np is not read
expect "--hostfile hosts.txt -np $more true" --hostfile hosts.txt -np "$more" true
expect "-H a,b -np $more true" -H a,b -np "$more" true
got=$(SLURM_JOB_ID=7 PATH="$tmp/bin:$PATH" "$root/tools/mpirun" -np "$more" true | head -1)
[ "$got" = "args: -np $more true" ] || { echo "FAIL: inside a Slurm allocation: '$got'"; fail=1; }
got=$(FAKE_MPI=MPICH wrapper -np "$more" true | head -1)
[ "$got" = "args: -np $more true" ] || { echo "FAIL: another MPI got flags: '$got'"; fail=1; }
# as root the allow-root variables, as another user not
want="root: "
[ "$(id -u)" -eq 0 ] && want="root: 11"
got=$(wrapper -np 1 true | tail -1)
[ "$got" = "$want" ] || { echo "FAIL: as uid $(id -u): '$got', not '$want'"; fail=1; }
# tools/ on PATH before the real mpirun: the wrapper finds that one, not itself
got=$(env -u SLURM_JOB_ID -u PBS_JOBID PATH="$root/tools:$tmp/bin:$PATH" "$root/tools/mpirun" -np 1 true | head -1)
[ "$got" = "args: -np 1 true" ] || { echo "FAIL: tools/ on PATH: '$got'"; fail=1; }
# no mpirun: one line, exit code 2
mkdir "$tmp/empty"
err=$(env PATH="$tmp/empty" /bin/bash "$root/tools/mpirun" -np 1 true 2>&1); rc=$?
[ $rc -eq 2 ] && [[ $err == "tools/mpirun: mpirun not found"* ]] ||
  { echo "FAIL: without mpirun on PATH: exit $rc: $err"; fail=1; }
exit $fail
