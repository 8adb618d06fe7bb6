# Sourced by the CI jobs (run_sanitizers.sh, run_fuzz.sh): on exit, one summary line
# "JOB: RESULT; total N s, exit S", where RESULT is what the job set in $result, or the
# $stage it failed in. Sets start, stage, result and a temporary $log removed on exit.
job_name=$1
start=$SECONDS
stage="install_deps"
result=""
log=$(mktemp)
# shellcheck disable=SC2317 # called by the EXIT trap
summary() {
  local status=$?
  rm -f "$log"
  [ -z "$result" ] && result="failed during ${stage}"
  echo "${job_name}: ${result}; total $((SECONDS - start)) s, exit ${status}"
}
trap summary EXIT
