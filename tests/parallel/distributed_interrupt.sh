#!/usr/bin/env bash
# SIGINT / SIGTERM to the ranks of a distributed run (docs/parallel.md, "Interrupts"): the run
# ends at its next row with a checkpoint, summary.json "interrupted", every rank's exit status
# 128 + the signal (mpirun's too); continued with --resume on another number of ranks, it
# writes the uninterrupted one-process run's timeseries.csv, byte for byte.
#  1. DECK (with a --set option per SET) runs on 2 ranks to a late end_time;
#     once its timeseries.csv has more than ROWS rows the ranks are sent SIGNAL (their own processes, not
#     mpirun: Open MPI's mpirun answers a SIGINT by aborting the job).
#  2. The folder must say "interrupted" by SIGNAL and hold a checkpoint.
#  3. It is continued on 3 ranks to an end_time 20 % past the interrupted step's time, and
#     one process runs the deck to that end_time uninterrupted: the two timeseries.csv (and
#     breaks.csv, with fracture) must be the same bytes.
# distributed_interrupt.sh LSMA MPIEXEC DECK OUT SIGNAL ROWS [SET...]
set -euo pipefail
lsma=$1 mpiexec=$2 deck=$3 out=$4 signal=$5 rows=$6
shift 6
sets_args=()
for s in "$@"; do sets_args+=(--set "$s"); done
fail() { echo "distributed_interrupt: $*" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"

"$mpiexec" -np 2 --oversubscribe "$lsma" run "$deck" --quiet --out "$out/run" \
  "${sets_args[@]}" --set analysis.end_time=10.0 2>"$out/stderr.txt" &
launcher=$!
# A failing check must not leave the 10 s run behind.
trap 'kill -KILL $launcher $(pgrep -f -- "--out $out/run") 2>/dev/null || true' EXIT
for _ in $(seq 300); do
  [[ -f $out/run/timeseries.csv ]] && (($(wc -l <"$out/run/timeseries.csv") > rows)) && break
  sleep 0.1
done
(($(wc -l <"$out/run/timeseries.csv") > rows)) || fail "the run wrote $rows rows not within 30 s"
# The ranks are the launcher's grandchildren or children: every lsma process with our --out.
ranks=$(pgrep -f -- "--out $out/run" | grep -vx "$launcher" || true)
for pid in $ranks; do
  [[ $(tr '\0' ' ' </proc/"$pid"/cmdline) == "$mpiexec"* ]] || kill -s "$signal" "$pid" || true
done
rc=0
wait "$launcher" || rc=$?
number=$(kill -l "$signal")
((rc == 128 + number)) || fail "exit status $rc, expected $((128 + number)): $(cat "$out/stderr.txt")"
grep -q "\"status\": \"interrupted\"" "$out/run/summary.json" || fail "summary.json not interrupted"
grep -q "SIG$signal received; stopped after step" "$out/run/summary.json" ||
  fail "summary.json does not name SIG$signal"
[[ -f $out/run/checkpoint.lsma ]] || fail "no checkpoint"

# The interrupted step's time, from the last row; the continuation and the reference end 20 %
# past it.
last=$(tail -n 1 "$out/run/timeseries.csv")
end_time=$(awk -F, '{printf "%.17g", 1.2 * $1}' <<<"$last")
"$mpiexec" -np 3 --oversubscribe "$lsma" run "$deck" --quiet --resume "$out/run" \
  "${sets_args[@]}" --set "analysis.end_time=$end_time" || fail "the continuation failed"
"$lsma" run "$deck" --quiet --out "$out/one" "${sets_args[@]}" \
  --set "analysis.end_time=$end_time" || fail "the one-process run failed"
cmp "$out/run/timeseries.csv" "$out/one/timeseries.csv" ||
  fail "the continued timeseries.csv differs from one process's"
if [[ -f $out/one/breaks.csv ]]; then
  cmp "$out/run/breaks.csv" "$out/one/breaks.csv" ||
    fail "the continued breaks.csv differs from one process's"
fi
grep -q "\"status\": \"completed\"" "$out/run/summary.json" || fail "continuation not completed"
echo "interrupted at $(cut -d, -f2 <<<"$last") steps, continued on 3 ranks to t = $end_time s"
