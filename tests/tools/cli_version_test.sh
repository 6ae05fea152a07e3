#!/usr/bin/env bash
# both executables answer --version and --help, and reject unknown options with exit code 2
set -u
bin=$1 version=$2 fail=0
for exe in evorof robot3d; do
  out=$("$bin/$exe" --version) || { echo "$exe --version failed"; fail=1; }
  [ "$out" = "$exe $version" ] || { echo "$exe --version printed '$out'"; fail=1; }
  "$bin/$exe" --help | grep -q "Usage" || { echo "$exe --help has no usage"; fail=1; }
  "$bin/$exe" --no-such-option >/dev/null 2>&1; rc=$?
  [ $rc -eq 2 ] || { echo "$exe --no-such-option exited $rc, expected 2"; fail=1; }
  # a mistyped flag: the nearest flag of the command
  command=run; [ $exe = evorof ] && command=replay-organism
  err=$("$bin/$exe" $command --durration 1 x 2>&1 >/dev/null)
  [[ $err == *'(did you mean `--duration`?)'* ]] || { echo "$exe run --durration: $err"; fail=1; }
done
exit $fail
