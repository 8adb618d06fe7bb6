// Google Benchmark's main, with the version of this build in the JSON's context: every kept
// measurement names the code it measured.
#pragma once

#include "reference_engine/run_info.hpp"

#include <benchmark/benchmark.h>

namespace gfdr {

inline int run_benchmarks(int argc, char** argv) {
    benchmark::AddCustomContext("gfdr_version", version_string());
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}

} // namespace gfdr
