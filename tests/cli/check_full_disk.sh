#!/usr/bin/env bash
# hemo-solve on a full disk, and over an earlier run's results (docs/outputs.md). A small file system (tmpfs, in
# a mount namespace of this test's own) of sizes that make the disk fill during each of the run's files in turn:
#   A. into a fresh directory, every 32 kB from 4 kB to past the smallest size the run completes in (found by
#      bisection), with and without --checkpoint-every, and every 4 kB over the last 48 kB below it (the small
#      files written last); FIELDS_CASE (no openings, so no time series: the field file comes first) every 4 kB
#      up to 64 kB. A run either completes (exit 0, every file) or exits 1 with one line naming the file and
#      "no space left on the device", leaving no file (with --checkpoint-every: only the checkpoint, named).
#   B. with --force over an earlier run's results (snapshots every 150 steps, this run's every 100), every 32 kB
#      from the earlier results' size to past both: a failure leaves them byte for byte; a completed run leaves
#      its own files and none of the earlier run's pictures.
#   C. a --force run killed (SIGKILL) mid-run leaves the earlier results byte for byte, and the next run removes
#      what it left.
# Usage: check_full_disk.sh SOLVER CASE FIELDS_CASE WORK
set -u
solver=$1 case=$2 fields_case=$3 work=$4
if [[ ${HEMO_FULL_DISK_INSIDE:-0} != 1 ]]; then
  rm -rf "$work" && mkdir -p "$work/disk"
  # A private mount namespace: as root directly, otherwise as root of a new user namespace.
  if [[ $(id -u) -eq 0 ]]; then ns=(unshare --mount); else ns=(unshare --user --map-root-user --mount); fi
  HEMO_FULL_DISK_INSIDE=1 exec "${ns[@]}" bash "$0" "$@"
fi
disk="$work/disk" out="$work/disk/out"
failures=0 completed=0
declare -A failed_files=()
fail() { echo "$*"; failures=$((failures + 1)); }
files_in() { (cd "$1" 2> /dev/null && find . -type f | sed 's|^\./||' | sort | tr '\n' ' '); }

mount_disk() {
  umount "$disk" 2> /dev/null
  mount -t tmpfs -o size=${1}k tmpfs "$disk" || { echo "cannot mount a tmpfs on $disk"; exit 1; }
}
# Runs CASE into $out [with a checkpoint every N steps] [--force]; stderr in $work/err.
run_into_out() {
  local case=$1 checkpoint=$2 force=$3 extra=()
  [[ $checkpoint -gt 0 ]] && extra+=(--checkpoint-every $checkpoint)
  [[ $force -eq 1 ]] && extra+=(--force)
  "$solver" "$case" --out "$out" --quiet "${extra[@]}" 2> "$work/err"
}
# Checks a failed run's one line; records the file it names.
check_failure_line() {
  local label=$1 code=$2 message lines file
  message=$(cat "$work/err") lines=$(wc -l < "$work/err")
  [[ $code -eq 1 && $lines -eq 1 && $message == *"write failed: no space left on the device"* &&
     $message == *"this run's outputs were removed and $out holds what it held before"* ]] ||
    fail "$label: exit $code, $lines line(s): $message"
  file=${message#hemo-solve: error: $out/}
  [[ $file == .hemo-partial-* ]] && file=${file#*/}  # the staging directory
  file=${file%%:*}
  [[ -n $file && $file != hemo-solve* ]] && failed_files[$file]=1
}

# A. A fresh directory.
check_fresh() {
  local case=$1 kb=$2 checkpoint=$3 label="A: $(basename "$1") on ${2} kB, checkpoint every $3" code left
  mount_disk "$kb"
  run_into_out "$case" "$checkpoint" 0
  code=$? left=$(files_in "$out")
  if [[ $code -eq 0 ]]; then
    completed=$((completed + 1))
    [[ -f $out/summary.json && -f $out/fields.h5 && -f $out/fields.xdmf ]] || fail "$label: exit 0 without every file: $left"
    return
  fi
  check_failure_line "$label" $code
  if [[ $checkpoint -gt 0 && -f $out/checkpoint.h5 ]]; then
    [[ $left == "checkpoint.h5 " ]] || fail "$label: files left beside the checkpoint: $left"
    grep -q "$out/checkpoint.h5 is kept (continue with --restart" "$work/err" || fail "$label: the checkpoint kept is not named"
  else
    [[ -z $left ]] || fail "$label: files left: $left"
  fi
}
low=4 high=4096
mount_disk $high
run_into_out "$case" 0 0 || { echo "the run does not complete on $high kB"; exit 1; }
while (( high - low > 4 )); do
  mid=$(( (low + high) / 8 * 4 ))
  mount_disk $mid
  if run_into_out "$case" 0 0; then high=$mid; else low=$mid; fi
done
for kb in $(seq 4 32 $((high + 32))); do
  check_fresh "$case" "$kb" 0
  check_fresh "$case" "$kb" 100
done
for kb in $(seq $((high - 48)) 4 $high); do check_fresh "$case" "$kb" 0; done
for kb in $(seq 4 4 64); do check_fresh "$fields_case" "$kb" 0; done
echo "A: the run completes from $high kB; $completed runs completed; the disk filled while writing: ${!failed_files[*]}"
for f in fields.h5 checkpoint.h5 png/velocity_100.png timeseries.png fields.xdmf case.resolved.json summary.json; do
  [[ -n ${failed_files[$f]:-} ]] || fail "A: no size filled the disk while writing $f"
done

# B. Over an earlier run's results.
sed 's/"output_interval_steps": 100/"output_interval_steps": 150/' "$case" > "$work/every150.json"
umount "$disk"
"$solver" "$work/every150.json" --out "$work/earlier" --quiet || fail "B: the earlier run failed"
earlier_kb=$(du -sk "$work/earlier" | cut -f1)
new_pictures="pressure_100.png pressure_200.png pressure_300.png pressure_final.png velocity_100.png velocity_200.png velocity_300.png velocity_final.png "
b_failed=0 b_completed=0
for kb in $(seq $((earlier_kb + 16)) 32 $((earlier_kb + high + 64))); do
  label="B: --force over the earlier results on $kb kB"
  mount_disk "$kb"
  cp -r "$work/earlier" "$out" 2> /dev/null || continue
  run_into_out "$case" 0 1
  code=$?
  if [[ $code -eq 0 ]]; then
    b_completed=$((b_completed + 1))
    [[ $(cd "$out/png" && ls | sort | tr '\n' ' ') == "$new_pictures" ]] || fail "$label: png/ holds $(files_in "$out/png")"
    grep -q '"output_interval_steps": 100' "$out/case.resolved.json" || fail "$label: case.resolved.json is not the new run's"
  else
    b_failed=$((b_failed + 1))
    check_failure_line "$label" $code
    diff -r "$work/earlier" "$out" > /dev/null || fail "$label: the earlier results changed: $(diff -rq "$work/earlier" "$out" | head -3)"
  fi
done
echo "B: over the earlier results ($earlier_kb kB): $b_failed runs failed, $b_completed completed"
[[ $b_failed -gt 0 && $b_completed -gt 0 ]] || fail "B: the sizes did not give both failures and completions"
umount "$disk"

# C. A --force run killed mid-run.
sed 's/"steps": 300/"steps": 300000/' "$case" > "$work/long.json"
rm -rf "$out" && cp -r "$work/earlier" "$out"
"$solver" "$work/long.json" --out "$out" --quiet --force 2> /dev/null &
pid=$!
sleep 1.5
kill -KILL $pid
wait $pid 2> /dev/null
[[ -n $(find "$out" -maxdepth 1 -name '.hemo-partial-*') ]] || fail "C: the killed run left no staging directory (was it killed mid-run?)"
diff -r -x '.hemo-partial-*' "$work/earlier" "$out" > /dev/null || fail "C: the killed run changed the earlier results"
run_into_out "$case" 0 1 || fail "C: the run after the killed one failed"
[[ -z $(find "$out" -maxdepth 1 -name '.hemo-partial-*') ]] || fail "C: the killed run's staging directory is still there"

[[ $failures -eq 0 ]] && echo "full disk, --force and a killed run: every directory holds one run's complete results or nothing"
exit $((failures > 0))
