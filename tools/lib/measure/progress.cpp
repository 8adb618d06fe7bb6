#include "progress.hpp"

#include <cstdio>

namespace gfdr::verify {

void report_progress(const RunOptions& options, const std::string& stage, int done, int total) {
    if (options.quiet) return;
    std::fprintf(stderr, "\r[verify] %s: %d / %d realizations   ", stage.c_str(), done, total);
    if (done == total) std::fprintf(stderr, "\n");
}

} // namespace gfdr::verify
