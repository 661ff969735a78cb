#!/usr/bin/env bash
# Runs the patient-pipeline fuzzer for a bounded time on a scratch copy of the example patients
# (libFuzzer adds new inputs to its first corpus directory, which must not be the source tree).
# On a finding it prints the fuzzer's report and keeps the input that triggered it in the current
# directory (ctest: build/tests/) as patient-fuzz-crash-*, so it can be replayed:
#   build/tests/patient_fuzz patient-fuzz-crash-...
set -uo pipefail
fuzzer=$1; patients=$2; seconds=${3:-20}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus"
cp "$patients"/*.json "$work/corpus/"
# -error_exitcode=1: libFuzzer's default (77) is ctest's usual "skipped" code.
"$fuzzer" -max_total_time="$seconds" -seed=1 -timeout=10 -rss_limit_mb=2048 -max_len=8192 -error_exitcode=1 \
  -artifact_prefix="$work/" "$work/corpus" >"$work/log" 2>&1
status=$?
if [ "$status" -ne 0 ]; then
  grep -E "patient_fuzz finding|ERROR: |runtime error|SUMMARY" "$work/log" | head -n 20
  tail -n 30 "$work/log"
  for f in "$work"/crash-* "$work"/timeout-* "$work"/oom-* "$work"/leak-*; do
    [ -e "$f" ] && cp "$f" "./patient-fuzz-$(basename "$f")" && echo "input kept: $PWD/patient-fuzz-$(basename "$f")"
  done
  exit "$status"
fi
tail -n 3 "$work/log"
