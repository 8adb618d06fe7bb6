// How a measurement runs: the threads its realizations use, and whether it reports progress.
#pragma once

#include <string>

namespace gfdr::verify {

struct RunOptions {
    int threads = 1;
    bool quiet = false;
};

// "\r[verify] STAGE: DONE / TOTAL realizations" on stderr unless quiet; a newline when done.
void report_progress(const RunOptions& options, const std::string& stage, int done, int total);

} // namespace gfdr::verify
