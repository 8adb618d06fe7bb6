#!/usr/bin/env bash
# golden-diff on small synthetic tables: what it must accept and what it must reject.
# Usage: golden_diff_test.sh GOLDEN_DIFF
set -euo pipefail
diff_tool=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# A header and rows of tab-separated cells.
table() {
  local path=$1
  shift
  printf '%s\n' "$@" | tr ' ' '\t' >"$path"
}
expect() { # expect CODE ARGS...: golden-diff must exit with CODE
  local code=$1
  shift
  local got=0
  "$diff_tool" "$@" >"$work/out" 2>&1 || got=$?
  if [ "$got" != "$code" ]; then
    echo "golden-diff $*: exit $got, expected $code" >&2
    cat "$work/out" >&2
    exit 1
  fi
}

table "$work/old.tsv" "omega density_measured density_error S S_error" "1 0.50 0.01 2.0 0.1" "2 0.40 0.01 1.0 0.1"
cp "$work/old.tsv" "$work/same.tsv"
expect 0 "$work/same.tsv" "$work/old.tsv"

# Another trajectory: values within their errors, errors within their sampling error.
table "$work/close.tsv" "omega density_measured density_error S S_error" "1 0.51 0.011 2.1 0.09" "2 0.39 0.0095 1.05 0.11"
expect 0 "$work/close.tsv" "$work/old.tsv" --error-blocks 50
# ... fails without --error-blocks (error columns then compared at 1e-9).
expect 1 "$work/close.tsv" "$work/old.tsv"

# A_measured pairs with A_error: 10 errors off is a difference.
table "$work/far.tsv" "omega density_measured density_error S S_error" "1 0.60 0.01 2.0 0.1" "2 0.40 0.01 1.0 0.1"
expect 1 "$work/far.tsv" "$work/old.tsv" --error-blocks 50
grep -q "column density_measured" "$work/out" || { echo "did not name density_measured" >&2; exit 1; }

# An error five times smaller is not a sampling fluctuation for 50 blocks (sd of log 0.2).
table "$work/small_error.tsv" "omega density_measured density_error S S_error" "1 0.50 0.01 2.0 0.02" "2 0.40 0.01 1.0 0.1"
expect 1 "$work/small_error.tsv" "$work/old.tsv" --error-blocks 50
grep -q "column S_error" "$work/out" || { echo "did not name S_error" >&2; exit 1; }
# ... but it is for 3 blocks (sd of log 1.0).
expect 0 "$work/small_error.tsv" "$work/old.tsv" --error-blocks 3

# --kurtosis: an error 2.2 times smaller, for 50 blocks, is too far for Gaussian blocks (log
# ratio 0.8, sd 0.14, threshold ~3.8 sd) but not for blocks of kurtosis 9 (sd 0.29); the
# prefix picks the columns: the same ratio in density_error is still a difference.
table "$work/k_spectrum.tsv" "omega density_measured density_error S S_error" "1 0.50 0.01 2.0 0.045" "2 0.40 0.01 1.0 0.1"
table "$work/k_density.tsv" "omega density_measured density_error S S_error" "1 0.50 0.0045 2.0 0.1" "2 0.40 0.01 1.0 0.1"
expect 1 "$work/k_spectrum.tsv" "$work/old.tsv" --error-blocks 50
expect 0 "$work/k_spectrum.tsv" "$work/old.tsv" --error-blocks 50 --kurtosis S_=9
expect 1 "$work/k_density.tsv" "$work/old.tsv" --error-blocks 50 --kurtosis S_=9
grep -q "column density_error" "$work/out" || { echo "did not name density_error" >&2; exit 1; }
expect 2 "$work/k_spectrum.tsv" "$work/old.tsv" --error-blocks 50 --kurtosis S_=0.5
expect 2 "$work/k_spectrum.tsv" "$work/old.tsv" --error-blocks 50 --kurtosis =9

# The grid column has no error: compared by tolerance.
table "$work/grid.tsv" "omega density_measured density_error S S_error" "1.5 0.50 0.01 2.0 0.1" "2 0.40 0.01 1.0 0.1"
expect 1 "$work/grid.tsv" "$work/old.tsv" --error-blocks 50
expect 0 "$work/grid.tsv" "$work/old.tsv" --error-blocks 50 --skip omega
# --partner: lhs_T0's error is lhs_error. 10 errors off is a difference, within errors is not.
table "$work/p_old.tsv" "omega lhs_T0 lhs_error" "1 0.60 0.02" "2 0.50 0.02"
table "$work/p_close.tsv" "omega lhs_T0 lhs_error" "1 0.62 0.021" "2 0.49 0.019"
table "$work/p_far.tsv" "omega lhs_T0 lhs_error" "1 0.80 0.02" "2 0.50 0.02"
expect 0 "$work/p_close.tsv" "$work/p_old.tsv" --error-blocks 50 --partner lhs_T0=lhs_error
expect 1 "$work/p_far.tsv" "$work/p_old.tsv" --error-blocks 50 --partner lhs_T0=lhs_error
expect 2 "$work/p_close.tsv" "$work/p_old.tsv" --partner lhs_T0

# Checks tables: a power row (power = 1) and a score row (error 1, expected 0: a worst of n
# scores) are compared by `passed` alone; a row that stops passing, power, score or not, is a
# difference, and an ordinary row is compared by its error.
table "$work/c_old.tsv" "measured error expected z threshold power passed" \
  "0.50 0.01 0.5 0 4.4 0 1" "-593 1 0 -593 7.9 1 1" "2.0 1 0 2.0 6.0 0 1"
table "$work/c_close.tsv" "measured error expected z threshold power passed" \
  "0.51 0.01 0.5 1 4.4 0 1" "-4156 1 0 -4156 8.6 1 1" "-5.4 1 0 -5.4 6.0 0 1"
table "$work/c_lost.tsv" "measured error expected z threshold power passed" \
  "0.51 0.01 0.5 1 4.4 0 1" "-2 1 0 -2 8.6 1 0" "2.0 1 0 2.0 6.0 0 1"
table "$work/c_score_lost.tsv" "measured error expected z threshold power passed" \
  "0.51 0.01 0.5 1 4.4 0 1" "-593 1 0 -593 7.9 1 1" "6.5 1 0 6.5 6.0 0 0"
table "$work/c_far.tsv" "measured error expected z threshold power passed" \
  "0.60 0.01 0.5 10 4.4 0 1" "-593 1 0 -593 7.9 1 1" "2.0 1 0 2.0 6.0 0 1"
expect 0 "$work/c_close.tsv" "$work/c_old.tsv" --error-blocks 50 --skip z
expect 1 "$work/c_lost.tsv" "$work/c_old.tsv" --error-blocks 50 --skip z
grep -q "row 2 column passed" "$work/out" || { echo "did not name the lost power check" >&2; exit 1; }
expect 1 "$work/c_score_lost.tsv" "$work/c_old.tsv" --error-blocks 50 --skip z
grep -q "row 3 column passed" "$work/out" || { echo "did not name the failed score" >&2; exit 1; }
expect 1 "$work/c_far.tsv" "$work/c_old.tsv" --error-blocks 50 --skip z
grep -q "row 1 column measured" "$work/out" || { echo "did not name the moved check" >&2; exit 1; }

# --edge-nan: NaN at a data-dependent grid's ends is accepted, in a middle row it is not.
table "$work/e_old.tsv" "S S_error" "nan nan" "1.0 0.1" "2.0 0.1" "3.0 0.1"
table "$work/e_ends.tsv" "S S_error" "0.5 0.1" "1.0 0.1" "2.0 0.1" "nan nan"
table "$work/e_middle.tsv" "S S_error" "nan nan" "nan nan" "2.0 0.1" "3.0 0.1"
expect 0 "$work/e_ends.tsv" "$work/e_old.tsv" --error-blocks 50 --edge-nan
# 8 cells, 4 with a NaN on one side skipped: they are not counted as compared.
grep -q "4 cells compared .*, 4 NaN end-row cells skipped" "$work/out" ||
  { echo "miscounted the skipped end-row cells:" >&2; cat "$work/out" >&2; exit 1; }
expect 1 "$work/e_ends.tsv" "$work/e_old.tsv" --error-blocks 50
expect 1 "$work/e_middle.tsv" "$work/e_old.tsv" --error-blocks 50 --edge-nan
# Per-column chi^2: 50 rows each 1.5 combined errors high pass one by one (threshold ~4.4) but
# sum z^2 = 112.5 > chi^2_50's 2.5e-4 point (~93; two statistical columns share 5e-4): a coherent shift. Rows alternating +-1.0
# (sum 50) are scatter. --rows-per-dof S_=10 (rows correlated over ~10) makes the limit
# 10 chi^2_5 (~250): a correlated curve's wander is not a shift.
rows_old=() rows_shift=() rows_scatter=()
for i in $(seq 1 50); do
  rows_old+=("$i 1.0 0.1")
  rows_shift+=("$i $(awk -v s=0.1 'BEGIN { printf "%.6f", 1.0 + 1.5 * sqrt(2) * s }') 0.1")
  rows_scatter+=("$i $(awk -v i="$i" 'BEGIN { printf "%.6f", 1.0 + (i % 2 ? 1 : -1) * 0.1 * sqrt(2) }') 0.1")
done
table "$work/x_old.tsv" "omega S S_error" "${rows_old[@]}"
table "$work/x_shift.tsv" "omega S S_error" "${rows_shift[@]}"
table "$work/x_scatter.tsv" "omega S S_error" "${rows_scatter[@]}"
expect 1 "$work/x_shift.tsv" "$work/x_old.tsv" --error-blocks 50
grep -q "column S: sum of z^2 over 50 rows 112.5" "$work/out" ||
  { echo "did not name the coherent shift:" >&2; cat "$work/out" >&2; exit 1; }
grep -q "row .* column S:" "$work/out" && { echo "a single cell failed:" >&2; cat "$work/out" >&2; exit 1; }
expect 0 "$work/x_scatter.tsv" "$work/x_old.tsv" --error-blocks 50
expect 0 "$work/x_shift.tsv" "$work/x_old.tsv" --error-blocks 50 --rows-per-dof S=10
expect 0 "$work/x_shift.tsv" "$work/x_old.tsv" --error-blocks 50 --rows-per-dof x_old.tsv:S=10
expect 1 "$work/x_shift.tsv" "$work/x_old.tsv" --error-blocks 50 --rows-per-dof other.tsv:S=10
expect 2 "$work/x_shift.tsv" "$work/x_old.tsv" --rows-per-dof S=0.5
expect 2 "$work/x_shift.tsv" "$work/x_old.tsv" --rows-per-dof =3
expect 2 "$work/x_shift.tsv" "$work/x_old.tsv" --tolerance S=x,1
# compare.toml in the golden folder: its options apply without any on the command line; a key or
# value it does not know is bad input.
mkdir -p "$work/g" "$work/n"
cp "$work/old.tsv" "$work/g/t.tsv"
cp "$work/close.tsv" "$work/n/t.tsv"
expect 1 "$work/n" "$work/g"
printf 'error_blocks = 50\nskip = ["omega"]\n' >"$work/g/compare.toml"
expect 0 "$work/n" "$work/g"
cp "$work/grid.tsv" "$work/n/t.tsv"
expect 0 "$work/n" "$work/g" # omega skipped by the file
printf 'error_blocks = 50\n' >"$work/g/compare.toml"
expect 1 "$work/n" "$work/g"
expect 0 "$work/n" "$work/g" --skip omega # the command line adds to the file
printf 'error_block = 50\n' >"$work/g/compare.toml"
expect 2 "$work/n" "$work/g"
grep -q "compare.toml: error_block: expected one of" "$work/out" || { cat "$work/out" >&2; exit 1; }
printf 'error_blocks = 50\nkurtosis = { S_ = 0.5 }\n' >"$work/g/compare.toml"
expect 2 "$work/n" "$work/g"
grep -q "kurtosis.S_: expected a number in" "$work/out" || { cat "$work/out" >&2; exit 1; }
printf 'error_blocks = [\n' >"$work/g/compare.toml"
expect 2 "$work/n" "$work/g"
echo "golden-diff: all cases behave"
