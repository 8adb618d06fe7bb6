# Runs a benchmark executable on the named benchmarks and fails unless every one of them ran
# and reported every counter: a filter that matches nothing exits 0 on its own, so a renamed
# benchmark would leave the smoke test passing on nothing.
#   cmake -DBENCH=exe -DOUT=file.json -DBENCHMARKS=name,name -DCOUNTERS=counter,counter
#         [-DARGS=arg,arg] -P check_bench_smoke.cmake
# Names are the registered ones, without the /min_time:... suffix; commas separate list items
# (a semicolon would split the test's command line).
foreach(var BENCH OUT BENCHMARKS COUNTERS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_bench_smoke: -D${var}= is required")
  endif()
endforeach()
string(REPLACE "," ";" benchmarks "${BENCHMARKS}")
string(REPLACE "," ";" counters "${COUNTERS}")
string(REPLACE "," ";" args "${ARGS}")

# The trailing slash keeps a name from matching its longer relatives (cell:1 vs cell:1.5).
list(JOIN benchmarks "/|" alternatives)
file(REMOVE "${OUT}") # a stale report must not pass for this run
execute_process(
  COMMAND "${BENCH}" "--benchmark_filter=^(${alternatives}/)" --benchmark_out=${OUT}
          --benchmark_out_format=json ${args}
  RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "check_bench_smoke: ${BENCH} exited with ${status}")
endif()
set(report "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" report)
endif()
string(JSON runs ERROR_VARIABLE unreadable LENGTH "${report}" benchmarks)
if(unreadable) # the library writes nothing when the filter matches nothing
  message(FATAL_ERROR "check_bench_smoke: no benchmark report in ${OUT}: none of ${BENCHMARKS} ran")
endif()
set(missing "")
foreach(name IN LISTS benchmarks)
  set(found FALSE)
  if(runs GREATER 0)
    math(EXPR last "${runs} - 1")
    foreach(i RANGE ${last})
      string(JSON run_name GET "${report}" benchmarks ${i} run_name)
      string(FIND "${run_name}/" "${name}/" at)
      if(NOT at EQUAL 0)
        continue()
      endif()
      set(found TRUE)
      string(JSON failed ERROR_VARIABLE no_error GET "${report}" benchmarks ${i} error_occurred)
      if(failed)
        string(JSON why ERROR_VARIABLE ignored GET "${report}" benchmarks ${i} error_message)
        message(FATAL_ERROR "check_bench_smoke: ${run_name} failed: ${why}")
      endif()
      foreach(counter IN LISTS counters)
        string(JSON value ERROR_VARIABLE absent GET "${report}" benchmarks ${i} ${counter})
        if(absent OR NOT value GREATER 0)
          message(FATAL_ERROR
            "check_bench_smoke: ${run_name} reported no positive ${counter} (got '${value}')")
        endif()
      endforeach()
    endforeach()
  endif()
  if(NOT found)
    list(APPEND missing "${name}")
  endif()
endforeach()
if(missing)
  message(FATAL_ERROR "check_bench_smoke: benchmarks that did not run: ${missing}")
endif()
list(LENGTH benchmarks expected)
message(STATUS "check_bench_smoke: ${expected} benchmarks ran and reported ${COUNTERS}")
