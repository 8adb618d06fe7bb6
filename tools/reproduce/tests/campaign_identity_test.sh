#!/usr/bin/env bash
# A tiny campaign (Fig. 10's scene) gives the same bytes with 1 thread, 2 threads and 2 MPI
# ranks, and when killed (SIGKILL, at random moments of its master trajectory and of its
# realizations) and resumed; --report-only reduces it without running anything.
# Usage: campaign_identity_test.sh REPRODUCE [MPIRUN]
set -euo pipefail
reproduce=$1
mpirun=${2:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(--scale tiny --figure 10 --no-plots --quiet)

# Everything but the timings (which are apart, in timings.json) must be identical.
same() {
  diff -r "$1/figures" "$2/figures" >/dev/null || { echo "figures differ: $1 $2" >&2; diff -r "$1/figures" "$2/figures" | head -5 >&2; exit 1; }
  for f in "$1"/scenes/*/*.bin "$1"/scenes/*/*.ckpt; do
    cmp -s "$f" "$2/${f#"$1"/}" || { echo "realization file differs: ${f#"$1"/}" >&2; exit 1; }
  done
}

"$reproduce" "${args[@]}" --threads 1 --out "$work/one"
"$reproduce" "${args[@]}" --threads 2 --out "$work/two"
same "$work/one" "$work/two"
echo "1 thread = 2 threads"

# --report-only computes nothing and reduces what is there: Fig. 10 (complete) as the run wrote
# it, Fig. 11 (none of its scenes run) left out and named, the timings untouched; with one
# realization gone nothing requested is complete: exit 2.
cp -r "$work/one" "$work/interim"
"$reproduce" --scale tiny --figure 10 --figure 11 --no-plots --quiet --report-only --out "$work/interim"
cmp "$work/one/figures/fig10.json" "$work/interim/figures/fig10.json"
cmp "$work/one/timings.json" "$work/interim/timings.json"
grep -q "not reduced, ensembles incomplete: figure(s) 11" "$work/interim/figures/REPORT.md" ||
  { echo "the interim report does not name figure 11 as incomplete" >&2; exit 1; }
rm "$work/interim/scenes/r1_g0.01/stationary_0.bin"
status=0
"$reproduce" --scale tiny --figure 10 --no-plots --quiet --report-only --out "$work/interim" 2>/dev/null || status=$?
[ "$status" = 2 ] || { echo "report-only with nothing complete: exit $status, expected 2" >&2; exit 1; }
[ ! -f "$work/interim/scenes/r1_g0.01/stationary_0.bin" ] ||
  { echo "report-only ran a realization" >&2; exit 1; }
echo "report-only: interim reduction as expected"

# Figs. 1-4 read only a scene's master trajectory: with one of Fig. 8's realizations of the
# shared r = 0.992 scene gone, a report-only reduction still writes Fig. 1 as the run did and
# names Fig. 8 as incomplete.
"$reproduce" --scale tiny --figure 1 --figure 8 --no-plots --quiet --threads 2 --out "$work/masters"
cp -r "$work/masters" "$work/masters_interim"
rm "$work/masters_interim/scenes/r0.992_g0.001/small_plus_0.bin"
"$reproduce" --scale tiny --figure 1 --figure 8 --no-plots --quiet --report-only --out "$work/masters_interim"
cmp "$work/masters/figures/fig1.json" "$work/masters_interim/figures/fig1.json"
grep -q "not reduced, ensembles incomplete: figure(s) 8" "$work/masters_interim/figures/REPORT.md" ||
  { echo "the interim report does not name figure 8 as incomplete" >&2; exit 1; }
echo "report-only: master-only figures reduce beside an incomplete ensemble of the same scene"

# Resumed with masters still to run (Fig. 1's two scenes) and realizations missing from a scene
# whose master is done (Fig. 10's): they run side by side and come out as when run in order.
cp -r "$work/one" "$work/mixed"
rm "$work/mixed/scenes/r1_g0.01/stationary_1.bin" "$work/mixed/scenes/r1_g0.01/plus_2.bin"
"$reproduce" --scale tiny --figure 10 --figure 1 --no-plots --quiet --threads 2 --out "$work/mixed"
for f in "$work"/one/scenes/r1_g0.01/*; do cmp "$f" "$work/mixed/${f#"$work"/one/}"; done
cmp "$work/one/figures/fig10.json" "$work/mixed/figures/fig10.json"
cmp "$work/masters/figures/fig1.json" "$work/mixed/figures/fig1.json"
echo "masters beside the realizations of a mastered scene = run in order"

# A branch state laid out under another scene (here another scene's master) is refused with one
# line and exit 2, not branched from: the realization it would start is not written.
cp -r "$work/one" "$work/foreign"
cp "$work/masters/scenes/r0.992_g0.001/state_1.ckpt" "$work/foreign/scenes/r1_g0.01/state_1.ckpt"
rm "$work/foreign/scenes/r1_g0.01/stationary_1.bin"
status=0
"$reproduce" "${args[@]}" --threads 2 --out "$work/foreign" 2> "$work/foreign.err" || status=$?
[ "$status" = 2 ] && grep -q "laid out under another scene" "$work/foreign.err" &&
  [ ! -f "$work/foreign/scenes/r1_g0.01/stationary_1.bin" ] ||
  { echo "a foreign branch state: exit $status, $(cat "$work/foreign.err")" >&2; exit 1; }
echo "a branch state of another scene is refused"

# Only Fig. 11's remainder test reads the dg/g = 0.2 steps: with one of them missing, an interim
# report still reduces Fig. 8 (the same r = 0.992 scene) and Fig. 11 with r = 0.992.
"$reproduce" --scale tiny --figure 8 --figure 11 --no-plots --quiet --threads 2 --out "$work/large"
rm "$work/large/scenes/r0.992_g0.001/large_plus_0.bin"
# (without the scene's kept result, which would stand in for the interim one: kept_result_test.sh)
rm "$work/large/scenes/r0.992_g0.001/fig11.json"
"$reproduce" --scale tiny --figure 8 --figure 11 --no-plots --quiet --report-only --out "$work/large"
! grep -q "not reduced" "$work/large/figures/REPORT.md" ||
  { echo "a missing large step held back a figure" >&2; exit 1; }
grep -q '"t_fdr_over_t_eff_large_step": "pending"' "$work/large/figures/fig11.json" &&
  grep -q '"r = 0.992"' "$work/large/figures/fig11.json" ||
  { echo "fig11.json lacks r = 0.992 or its pending remainder test" >&2; exit 1; }
echo "report-only: a missing large step leaves out only the remainder test"

if [ -n "$mpirun" ]; then
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    "$mpirun" -np 2 --oversubscribe "$reproduce" "${args[@]}" --threads 1 --out "$work/mpi"
  same "$work/one" "$work/mpi"
  echo "1 thread = mpirun -np 2"
fi

# Killed twice: inside the master trajectory (after its second rung, before base.json) and
# among the realizations, each at a random moment; resumed each time.
kill_when() { # kill_when PATTERN COUNT: run the campaign, SIGKILL it once COUNT files match
  "$reproduce" "${args[@]}" --threads 2 --out "$work/killed" &
  local pid=$! 
  while [ "$(find "$work/killed/scenes" -name "$1" 2>/dev/null | wc -l)" -lt "$2" ]; do
    kill -0 "$pid" 2>/dev/null || { echo "the campaign ended before $2 files $1 existed" >&2; exit 1; }
    sleep 0.02
  done
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null || true
  [ ! -f "$work/killed/figures/claims.json" ] || { echo "killed campaign had already finished" >&2; exit 1; }
  echo "killed with $(find "$work/killed/scenes" -name '*.bin' | wc -l) files"
}
kill_when 'rung_2.bin' 1
[ ! -f "$work/killed/scenes/r1_g0.01/base.json" ] || echo "note: the master trajectory ended before the kill"
kill_when 'stationary_*.bin' $((3 + RANDOM % 6))
"$reproduce" "${args[@]}" --threads 2 --out "$work/killed"
same "$work/one" "$work/killed"
echo "killed twice and resumed = uninterrupted"
# Each process left its entry in runs/: the two killed ones unfinished, the last one finished.
status_text=$("$reproduce" --scale tiny --figure 10 --status --out "$work/killed")
case "$status_text" in
  *"spent: 3 runs (2 killed or still running)"*) echo "runs/: two killed runs and one finished" ;;
  *) echo "--status does not count two killed runs of three: $status_text" >&2; exit 1 ;;
esac
