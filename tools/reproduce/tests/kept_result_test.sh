#!/usr/bin/env bash
# A Fig. 11 result kept in its scene's folder (fig11.json) stands in for the scene's
# realizations: a campaign folder rebuilt from what golden_data keeps (base.json, check.json and
# fig11.json of each scene; no branch states, rungs or realizations) gives the same figure and
# claims as the folder it was taken from, runs nothing for the scenes whose result is kept, and
# runs again, from its stationarity check, a scene whose result is not.
# Usage: kept_result_test.sh REPRODUCE
set -euo pipefail
reproduce=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(--scale tiny --figure 11 --no-plots --quiet --threads 2)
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

# Report-only: every scene but the rerun one from its kept result, the rerun one pending.
rebuild "$work/interim"
"$reproduce" "${args[@]}" --report-only --out "$work/interim"
grep -q '"pending"' "$work/interim/figures/fig11.json" && grep -q "from the results kept" "$work/interim/figures/REPORT.md" ||
  { echo "report-only: the rerun scene is not pending or the kept results are not named" >&2; exit 1; }
echo "report-only: kept results reduced, the scene without one pending"

rebuild "$work/restored"
"$reproduce" "${args[@]}" --out "$work/restored"
! ls "$work"/restored/scenes/$kept/*.bin >/dev/null 2>&1 || { echo "a scene with a kept result was run again" >&2; exit 1; }
for f in "$work"/full/scenes/$rerun/*; do cmp "$f" "$work/restored/${f#"$work"/full/}"; done
cmp "$work/full/figures/claims.json" "$work/restored/figures/claims.json"
[ "$(without_key "$work/full/figures/fig11.json")" = "$(without_key "$work/restored/figures/fig11.json")" ] ||
  { echo "fig11.json differs from the one reduced from the realizations" >&2; exit 1; }
cmp "$work/full/scenes/$kept/fig11.json" "$work/restored/scenes/$kept/fig11.json"
echo "rebuilt folder: kept results used, the lost scene run again from its check: same figure and claims"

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
status=0
"$reproduce" "${args[@]}" --out "$work/foreign" 2>/dev/null || status=$?
[ "$status" = 2 ] || { echo "a kept result of another seed: exit $status, expected 2" >&2; exit 1; }
! ls "$work"/foreign/scenes/*/*.bin >/dev/null 2>&1 || { echo "ran with a foreign kept result" >&2; exit 1; }
echo "power: altered kept value read; other sizes not used; another seed refused"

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
echo "--keep-earlier: an unreducible figure keeps its earlier data and claims"
