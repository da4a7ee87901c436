#!/usr/bin/env bash
# hemo-solve stopped by SIGTERM, then by SIGINT, mid-run: exit 128 + the signal, one line on stderr naming the
# signal and the checkpoint, summary.json with status "interrupted", and a checkpoint that --restart accepts.
# Usage: check_interrupt.sh SOLVER CASE WORK
set -u
solver=$1 case=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0
for signal in TERM INT; do
  out="$work/$signal"
  "$solver" "$case" --out "$out" --quiet 2> "$work/$signal.err" &
  pid=$!
  sleep 2
  kill -s "$signal" "$pid"
  wait "$pid"
  code=$?
  expected=$((128 + $(kill -l "$signal")))
  message=$(cat "$work/$signal.err")
  lines=$(wc -l < "$work/$signal.err")
  if [[ $code -ne $expected || $lines -ne 1 || $message != *"interrupted by SIG$signal at step "* ||
        $message != *"checkpoint $out/checkpoint.h5 (continue with --restart $out/checkpoint.h5)"* ]]; then
    echo "SIG$signal: exit $code (expected $expected), $lines line(s): $message"
    failures=$((failures + 1))
  fi
  if ! grep -q '"status": "interrupted"' "$out/summary.json"; then
    echo "SIG$signal: summary.json does not say interrupted"
    failures=$((failures + 1))
  fi
  # The restart continues from the checkpoint (a few steps more, into a directory of its own).
  step=$(echo "$message" | sed -n 's/.* at step \([0-9]*\) of.*/\1/p')
  if ! "$solver" "$case" --restart "$out/checkpoint.h5" --steps $((step + 10)) --out "$work/$signal.resumed" --quiet; then
    echo "SIG$signal: the restart from the checkpoint at step $step failed"
    failures=$((failures + 1))
  elif ! grep -q "\"steps\": $((step + 10))" "$work/$signal.resumed/summary.json"; then
    echo "SIG$signal: the restart did not end at step $((step + 10))"
    failures=$((failures + 1))
  fi
done
[[ $failures -eq 0 ]] && echo "interrupted by SIGTERM and SIGINT: checkpoint, status and restart as expected"
exit $((failures > 0))
