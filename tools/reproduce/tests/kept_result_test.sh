#!/usr/bin/env bash
# A Fig. 11 result kept in its scene's folder (fig11.json) stands in for the scene's
# realizations: a campaign folder rebuilt from what golden_data keeps (base.json, check.json and
# fig11.json of each scene; no branch states, rungs or realizations) gives the same figure and
# claims as the folder it was taken from, runs nothing for the scenes whose result is kept, and
# runs again, from its stationarity check, a scene whose result is not.
# Usage: kept_result_test.sh REPRODUCE [MPIRUN]
set -euo pipefail
reproduce=$1
mpirun=${2:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
base_args=(--scale tiny --figure 11 --no-plots --quiet)
args=("${base_args[@]}" --threads 2)
kept=r0.992_g0.001 # its result is kept
rerun=r0.99_g0.001 # its result is lost with its realizations

"$reproduce" "${args[@]}" --out "$work/full"
for d in "$work"/full/scenes/*/; do
  [ -f "$d/fig11.json" ] || { echo "no kept result in $d" >&2; exit 1; }
done

# As golden_data keeps a campaign: the small files only, and one scene's result missing.
rebuild() { # rebuild FOLDER
  mkdir -p "$1/scenes"
  cp "$work/full/campaign.json" "$1/"
  for d in "$work"/full/scenes/*/; do
    mkdir -p "$1/scenes/$(basename "$d")"
    cp "$d"/{base,check,fig11}.json "$1/scenes/$(basename "$d")/"
  done
  rm "$1/scenes/$rerun/fig11.json"
}
without_key() { # the figure's data without the list of restitutions taken from kept results
  /usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); d.pop("from_kept_results",None); print(json.dumps(d,sort_keys=True))' "$1"
}

pending_is() { # pending_is FOLDER LIST: Fig. 11's pending restitutions are LIST (JSON)
  /usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d.get("pending")==json.loads(sys.argv[2]) else 1)' "$1/figures/fig11.json" "$2"
}
events_of() { /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["campaign_events"])' "$1/timings.json"; }

# Report-only: every scene but the rerun one from its kept result, the rerun one pending.
rebuild "$work/interim"
"$reproduce" "${args[@]}" --report-only --out "$work/interim"
pending_is "$work/interim" '[0.99]' && grep -q "from the results kept" "$work/interim/figures/REPORT.md" ||
  { echo "report-only: pending is not [0.99] or the kept results are not named" >&2; exit 1; }
echo "report-only: kept results reduced, the scene without one pending"

restored_as_full() { # restored_as_full FOLDER: kept scenes not run, the rest as in the full run
  for d in "$1"/scenes/*/; do
    [ "$(basename "$d")" = "$rerun" ] && continue
    ! ls "$d"*.bin >/dev/null 2>&1 || { echo "$(basename "$d"): its result is kept, but it ran again" >&2; exit 1; }
  done
  for f in "$work"/full/scenes/$rerun/*; do cmp "$f" "$1/${f#"$work"/full/}"; done
  cmp "$work/full/figures/claims.json" "$1/figures/claims.json"
  [ "$(without_key "$work/full/figures/fig11.json")" = "$(without_key "$1/figures/fig11.json")" ] ||
    { echo "$1: fig11.json differs from the one reduced from the realizations" >&2; exit 1; }
  [ "$(events_of "$work/full")" = "$(events_of "$1")" ] ||
    { echo "campaign_events: $(events_of "$work/full") from the files, $(events_of "$1") with kept results" >&2; exit 1; }
}
# --status reads the same listing the run uses: of the rebuilt folder, the kept scenes need
# nothing and the lost one its master and all its realizations; of the full folder without its
# kept results, nothing, and one task once a realization file is removed. It writes nothing.
status() { "$reproduce" --scale tiny --figure 11 --status --out "$1"; }
status "$work/interim" > "$work/status.txt"
grep -q "^$kept: Fig. 11 result kept; nothing to run$" "$work/status.txt" &&
  grep -q "^$rerun: master to run (branch states 0/6), stationary 0/" "$work/status.txt" ||
  { echo "--status of the rebuilt folder:" >&2; cat "$work/status.txt" >&2; exit 1; }
cp -r "$work/full" "$work/one_less"
rm "$work"/one_less/scenes/*/fig11.json
status "$work/one_less" > "$work/status.txt"
grep -q "^left: 0 tasks" "$work/status.txt" ||
  { echo "--status: the full folder has work left" >&2; cat "$work/status.txt" >&2; exit 1; }
rm "$work/one_less/scenes/$rerun/plus_3.bin"
files() { (cd "$1" && find . -type f -exec md5sum {} + | sort); }
before=$(files "$work/one_less")
status "$work/one_less" > "$work/status.txt"
[ "$(files "$work/one_less")" = "$before" ] || { echo "--status wrote into the campaign folder" >&2; exit 1; }
grep -q "^$rerun: master done, stationary 12/12, plus 11/12, minus 12/12; left" "$work/status.txt" &&
  grep -q "^left: 1 tasks" "$work/status.txt" &&
  grep -Eq "^branch states of $rerun, [0-9.]+ c/g apart: autocorrelation there K -?[0-9.]+ \+- [0-9.]+, Z -?[0-9.]+ \+- [0-9.]+ " "$work/status.txt" ||
  { echo "--status with one realization removed:" >&2; cat "$work/status.txt" >&2; exit 1; }
# The measured rate: runs/' events per thread second (the full run used 2 threads) on the one
# thread of this --status, and the events left at that rate.
/usr/bin/python3 - "$work/one_less" "$work/status.txt" <<'PY' || { cat "$work/status.txt" >&2; exit 1; }
import glob, json, re, sys
runs = [json.load(open(f)) for f in glob.glob(sys.argv[1] + "/runs/*.json")]
events = sum(r["events"] for r in runs)
thread_seconds = sum(r["wall_seconds"] * r["threads"] * r["ranks"] for r in runs if r["rank"] == 0)
text = open(sys.argv[2]).read()
left = float(re.search(r"^left: 1 tasks, ~([0-9.e+-]+) events", text, re.M).group(1))
hours, rate = map(float, re.search(r"^left at the rate measured so far: ~([0-9.e+-]+) h at "
                                   r"([0-9.e+-]+) events/s \(runs/: events per thread second x 1 "
                                   r"threads x 1 ranks\)$", text, re.M).groups())
expected = events / thread_seconds
if abs(rate / expected - 1) > 5e-3 or abs(hours / (left / rate / 3600) - 1) > 1e-2:
    sys.exit(f"measured rate {rate} (expected {expected}), {hours} h for {left} events")
# And per CPU second, from the entries that record CPU time (every one written by this build).
timed = [r for r in runs if "cpu_seconds" in r]
if len(timed) != len(runs) or not all(r["cpu_seconds"] > 0 for r in timed):
    sys.exit("a runs/ entry without CPU seconds")
cpu_expected = sum(r["events"] for r in timed) / sum(r["cpu_seconds"] for r in timed)
cpu_hours, cpu_rate = map(float, re.search(
    r"^left at the CPU rate so far: ~([0-9.e+-]+) h at ([0-9.e+-]+) events/s \(runs/: events per "
    r"CPU second x 1 threads x 1 ranks; pauses not counted\)$", text, re.M).groups())
if abs(cpu_rate / cpu_expected - 1) > 5e-3 or abs(cpu_hours / (left / cpu_rate / 3600) - 1) > 1e-2:
    sys.exit(f"CPU rate {cpu_rate} (expected {cpu_expected}), {cpu_hours} h for {left} events")
PY
# A damaged rung counts as missing: the master is to run again from the branch state before it
# (and the scene's branch-spacing line is left out, not the rest of the listing); the run lays
# it out again with the same bytes.
cp -r "$work/one_less" "$work/damaged_rung"
printf 'garbage' > "$work/damaged_rung/scenes/$rerun/rung_1.bin"
status "$work/damaged_rung" > "$work/status_damaged.txt" &&
  grep -q "^$rerun: master to run (branch states 1/6), " "$work/status_damaged.txt" &&
  grep -q "^left: 2 tasks" "$work/status_damaged.txt" &&
  ! grep -q "^branch states of $rerun," "$work/status_damaged.txt" ||
  { echo "--status with a damaged rung:" >&2; cat "$work/status_damaged.txt" >&2; exit 1; }
"$reproduce" "${args[@]}" --out "$work/damaged_rung"
for f in rung_1.bin plus_3.bin base.json; do
  cmp "$work/full/scenes/$rerun/$f" "$work/damaged_rung/scenes/$rerun/$f"
done
cmp "$work/full/figures/claims.json" "$work/damaged_rung/figures/claims.json"
echo "a damaged rung: listed as the master's to run, laid out again with the same bytes"
status_exit=0
"$reproduce" --scale tiny --status --out "$work/none" 2>/dev/null || status_exit=$?
[ "$status_exit" = 2 ] && [ ! -e "$work/none" ] || { echo "--status without a campaign: exit $status_exit" >&2; exit 1; }
echo "--status: what is left, as the run lists it"

rebuild "$work/restored"
"$reproduce" "${args[@]}" --out "$work/restored"
restored_as_full "$work/restored"
echo "rebuilt folder: kept results used, the lost scene run again from its check: same figure, claims, events"
if [ -n "$mpirun" ]; then # every rank lists the same tasks: the kept scenes on none
  rebuild "$work/restored_mpi"
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    "$mpirun" -np 2 --oversubscribe "$reproduce" "${base_args[@]}" --threads 1 --out "$work/restored_mpi"
  restored_as_full "$work/restored_mpi"
  echo "rebuilt folder under mpirun -np 2: the same"
fi

# A kept scene runs only what the other requested figures need of it: Fig. 3 its master (rungs,
# no realization), Fig. 7 also its stationary ensemble (no steps); Fig. 11 stays as kept.
for also in 3 7; do
  rebuild "$work/beside$also"
  "$reproduce" "${args[@]}" --figure "$also" --out "$work/beside$also"
  scene="$work/beside$also/scenes/$kept"
  ls "$scene"/rung_*.bin >/dev/null 2>&1 || { echo "--figure $also: the kept scene's master was not run" >&2; exit 1; }
  ! ls "$scene"/{plus,minus,large_plus,large_minus}_*.bin >/dev/null 2>&1 ||
    { echo "--figure $also: the kept scene ran step realizations Fig. $also does not need" >&2; exit 1; }
  if [ "$also" = 7 ]; then wanted=yes; else wanted=no; fi
  if ls "$scene"/stationary_*.bin >/dev/null 2>&1; then ran=yes; else ran=no; fi
  [ "$ran" = "$wanted" ] || { echo "--figure $also: stationary realizations run: $ran, needed: $wanted" >&2; exit 1; }
  [ "$(without_key "$work/full/figures/fig11.json")" = "$(without_key "$work/beside$also/figures/fig11.json")" ] ||
    { echo "--figure $also: fig11.json differs from the one reduced from the realizations" >&2; exit 1; }
done
echo "beside other figures: a kept scene runs only what they need of it"

# An interim reduction (a large step missing: the remainder test pending) is not kept, and gives
# way to a complete kept result.
cp -r "$work/full" "$work/partial"
rm "$work/partial/scenes/$kept/large_plus_0.bin"
"$reproduce" "${args[@]}" --report-only --out "$work/partial"
grep -q "r = 0.992 (reduced by" "$work/partial/figures/REPORT.md" ||
  { echo "the interim reduction was used instead of the complete kept result" >&2; exit 1; }
cmp "$work/full/scenes/$kept/fig11.json" "$work/partial/scenes/$kept/fig11.json"
rm "$work/partial/scenes/$kept/fig11.json"
"$reproduce" "${args[@]}" --report-only --out "$work/partial"
[ ! -f "$work/partial/scenes/$kept/fig11.json" ] || { echo "an interim reduction was kept" >&2; exit 1; }
grep -q '"t_fdr_over_t_eff_large_step": "pending"' "$work/partial/figures/fig11.json" ||
  { echo "the remainder test is not pending" >&2; exit 1; }
echo "interim: not kept; a complete kept result is used instead"

# Power: the claims do come from the kept file (an altered value shows up in the report) ...
rebuild "$work/altered"
sed -i '0,/"ours": [^,]*/s//"ours": 12345.5/' "$work/altered/scenes/$kept/fig11.json"
"$reproduce" "${args[@]}" --report-only --out "$work/altered"
grep -q '12345.5' "$work/altered/figures/claims.json" || { echo "the kept result was not read" >&2; exit 1; }
# ... a result of other ensemble sizes is not used (the scene is pending) ...
rebuild "$work/resized"
sed -i 's/"stationary": [0-9]*/"stationary": 99/' "$work/resized/scenes/$kept/fig11.json"
"$reproduce" "${args[@]}" --report-only --out "$work/resized"
grep -q "from the results kept" "$work/resized/figures/REPORT.md"
/usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if 0.992 in d["pending"] else 1)' "$work/resized/figures/fig11.json" ||
  { echo "a kept result of other ensemble sizes was used" >&2; exit 1; }
# ... and one of another seed is refused: exit 2, nothing run.
rebuild "$work/foreign"
sed -i 's/"seed": [0-9]*/"seed": 7/' "$work/foreign/scenes/$kept/fig11.json"
refused() { # refused FOLDER MESSAGE: the campaign exits 2 naming MESSAGE and runs nothing
  local status=0
  "$reproduce" "${args[@]}" --out "$1" 2>"$1.err" || status=$?
  [ "$status" = 2 ] && grep -q "$2" "$1.err" || { echo "$1: exit $status, expected 2 with '$2'" >&2; cat "$1.err" >&2; exit 1; }
  ! ls "$1"/scenes/*/*.bin >/dev/null 2>&1 || { echo "$1: ran with a foreign kept result" >&2; exit 1; }
}
refused "$work/foreign" "reduced at scale tiny, seed 7"
# ... as is another scene's result, or a file that is not a result.
rebuild "$work/moved"
cp "$work/full/scenes/r0.994_g0.001/fig11.json" "$work/moved/scenes/$kept/fig11.json"
refused "$work/moved" "the result of scene r0.994_g0.001"
rebuild "$work/broken"
sed -i 's/"claims"/"claimz"/' "$work/broken/scenes/$kept/fig11.json"
refused "$work/broken" "not a Fig. 11 result"
echo "power: altered kept value read; other sizes not used; another seed, scene or a broken file refused"

# --keep-earlier: a figure that cannot be reduced any more (no realizations, no kept results)
# keeps what the folder's earlier reduction wrote; without the flag there is nothing to report.
rebuild "$work/earlier"
rm "$work"/earlier/scenes/*/fig11.json
cp -r "$work/full/figures" "$work/earlier/"
status=0
"$reproduce" "${args[@]}" --report-only --out "$work/earlier" 2>/dev/null || status=$?
[ "$status" = 2 ] || { echo "report-only with nothing reducible: exit $status, expected 2" >&2; exit 1; }
"$reproduce" "${args[@]}" --report-only --keep-earlier --out "$work/earlier"
cmp "$work/full/figures/claims.json" "$work/earlier/figures/claims.json"
cmp "$work/full/figures/fig11.json" "$work/earlier/figures/fig11.json"
grep -q "Figure 11: kept as an earlier reduction" "$work/earlier/figures/REPORT.md" ||
  { echo "REPORT.md does not name the figure kept from the earlier reduction" >&2; exit 1; }
# A figure keeps its claims in its own file: a later claims.json without them (written by a
# reduction of other figures) loses nothing ...
rm "$work/earlier/figures/claims.json"
"$reproduce" "${args[@]}" --report-only --keep-earlier --out "$work/earlier"
cmp "$work/full/figures/claims.json" "$work/earlier/figures/claims.json"
# ... and a figure file from before that takes its claims from claims.json and gets them.
/usr/bin/python3 -c 'import json,sys; p=sys.argv[1]; d=json.load(open(p)); del d["claims"]; open(p,"w").write(json.dumps(d,indent=1)+"\n")' "$work/earlier/figures/fig11.json"
"$reproduce" "${args[@]}" --report-only --keep-earlier --out "$work/earlier"
cmp "$work/full/figures/claims.json" "$work/earlier/figures/claims.json"
grep -q '"claims"' "$work/earlier/figures/fig11.json" || { echo "an old figure file did not get its claims" >&2; exit 1; }
echo "--keep-earlier: an unreducible figure keeps its earlier data and claims (from its own file)"

# --keep-earlier within Fig. 11: a restitution the new reduction leaves pending (no realizations,
# no kept result) is taken from the folder's earlier fig11.json, with its panel, claims and
# T_eff / T point, in its place among the others: with every restitution there, the figure and
# claims are those reduced from the realizations.
without_keys() { # the figure without the lists of where its restitutions came from
  /usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); [d.pop(k,None) for k in ("from_kept_results","from_earlier_reduction")]; print(json.dumps(d,sort_keys=True))' "$1"
}
edit_json() { # edit_json FILE PYTHON: run PYTHON on the JSON d of FILE and write it back
  /usr/bin/python3 -c 'import json,sys; p=sys.argv[1]; d=json.load(open(p)); exec(sys.argv[2]); open(p,"w").write(json.dumps(d,indent=1)+"\n")' "$1" "$2"
}
rebuild "$work/carried"
# Pending now: r = 0.996 (between kept ones), 0.992 and 0.99.
rm "$work/carried/scenes/$kept/fig11.json" "$work/carried/scenes/r0.996_g0.001/fig11.json"
cp -r "$work/full/figures" "$work/carried/"
"$reproduce" "${args[@]}" --report-only --out "$work/carried"
pending_is "$work/carried" '[0.996, 0.992, 0.99]' || { echo "without --keep-earlier: not the three pending" >&2; exit 1; }
cp "$work/full/figures/"* "$work/carried/figures/"
edit_json "$work/carried/figures/fig11.json" 'd["provenance"]["version"]="earlier-build"'
"$reproduce" "${args[@]}" --report-only --keep-earlier --out "$work/carried"
[ "$(without_keys "$work/full/figures/fig11.json")" = "$(without_keys "$work/carried/figures/fig11.json")" ] ||
  { echo "--keep-earlier: the figure with three restitutions carried differs from the full one" >&2; exit 1; }
cmp "$work/full/figures/claims.json" "$work/carried/figures/claims.json"
grep -q "Figure 11: kept from an earlier reduction.*: r = 0.996 (reduced by earlier-build) r = 0.992 (reduced by earlier-build) r = 0.99 (reduced by earlier-build)\.$" "$work/carried/figures/REPORT.md" ||
  { echo "REPORT.md does not name the restitutions carried with their build" >&2; exit 1; }
# Carrying again from what it wrote changes nothing.
cp "$work/carried/figures/fig11.json" "$work/carried_once.json"
"$reproduce" "${args[@]}" --report-only --keep-earlier --out "$work/carried"
cmp "$work/carried_once.json" "$work/carried/figures/fig11.json"
# Only the pending ones are carried: an altered value of a reduced restitution (r = 0.999's
# T_eff / T) is not, one of a carried restitution (a claim of r = 0.992) is.
cp "$work/full/figures/fig11.json" "$work/carried/figures/"
edit_json "$work/carried/figures/fig11.json" 'd["panels"][-1]["series"][0]["y"][0]=777.5
[c.update(ours=12345.25) for c in d["claims"] if c["claim"].endswith(", r = 0.992")]'
"$reproduce" "${args[@]}" --report-only --keep-earlier --out "$work/carried"
# (Read as numbers: a digit string could stand inside another number of the figure.)
/usr/bin/python3 -c 'import json,sys
d = json.load(open(sys.argv[1])); claims = json.load(open(sys.argv[2]))
sys.exit(0 if d["panels"][-1]["series"][0]["y"][0] != 777.5
         and any(c["ours"] == 12345.25 for c in claims) else 1)' \
  "$work/carried/figures/fig11.json" "$work/carried/figures/claims.json" ||
  { echo "--keep-earlier: a reduced restitution was carried, or a carried one was not" >&2; exit 1; }
# An earlier figure that lacks a restitution leaves it pending, and a restitution it took from a
# kept result is named with that result's build.
rm -r "$work/carried/figures" && cp -r "$work/interim/figures" "$work/carried/" # r = 0.99 pending
edit_json "$work/carried/figures/fig11.json" 'd["provenance"]["version"]="earlier-build"
[k.update(version="kept-build-"+str(k["restitution"])) for k in d["from_kept_results"]]'
"$reproduce" "${args[@]}" --report-only --keep-earlier --out "$work/carried"
pending_is "$work/carried" '[0.99]' || { echo "--keep-earlier: an earlier pending restitution is not pending" >&2; exit 1; }
grep -q "Figure 11: kept from an earlier reduction.*: r = 0.996 (reduced by kept-build-0.996) r = 0.992 (reduced by kept-build-0.992)\.$" "$work/carried/figures/REPORT.md" ||
  { echo "REPORT.md: the carried restitutions not named with their builds" >&2; exit 1; }
# Power: an earlier figure not as reproduce writes it is refused (exit 2, nothing written): a
# claim naming none of its restitutions, a restitution without claims, no panels, a restitution
# that is not a number, a build that is not a string.
refused_earlier() { # refused_earlier PYTHON MESSAGE
  cp "$work/full/figures/"* "$work/carried/figures/"
  edit_json "$work/carried/figures/fig11.json" "$1"
  local before status=0
  before=$(files "$work/carried")
  "$reproduce" "${args[@]}" --report-only --keep-earlier --out "$work/carried" 2>"$work/carried.err" || status=$?
  [ "$status" = 2 ] && grep -q "$2" "$work/carried.err" && [ "$(wc -l < "$work/carried.err")" = 1 ] ||
    { echo "earlier figure edited by '$1': exit $status, expected 2 with '$2'" >&2; cat "$work/carried.err" >&2; exit 1; }
  [ "$(files "$work/carried")" = "$before" ] || { echo "'$1': the folder was written" >&2; exit 1; }
}
refused_earlier 'd["claims"][-1]["claim"]="no restitution"' "names 0 of its restitutions"
refused_earlier 'import re; d["claims"]=[c for c in d["claims"] if not re.search(r", r = 0[.]99(,|$)", c["claim"])]' "no claim names r = 0.99$"
refused_earlier 'd["panels"]=[]' "no panels"
refused_earlier 'd["panels"][-1]["series"][0]["x"][4]="a"' "not as reproduce wrote it"
refused_earlier 'd["from_earlier_reduction"]=[{"restitution": 0.992, "version": 5}]' "not as reproduce wrote it"
echo "--keep-earlier: Fig. 11's pending restitutions carried from the earlier figure, as reduced"
