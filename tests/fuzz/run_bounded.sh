#!/usr/bin/env bash
# Runs the patient fuzzer for a bounded time on a scratch copy of the example patients (libFuzzer
# adds new inputs to its first corpus directory, which must not be the source tree).
set -euo pipefail
fuzzer=$1; patients=$2; seconds=${3:-20}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus"
cp "$patients"/*.json "$work/corpus/"
"$fuzzer" -max_total_time="$seconds" -seed=1 -timeout=5 -rss_limit_mb=2048 -max_len=8192 \
  -artifact_prefix="$work/" "$work/corpus" 2>&1 | tail -n 5
