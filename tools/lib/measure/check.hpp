// A verification check: a measured value with its standard error against an expectation,
// judged by a z threshold chosen for a stated false-failure rate. A power check makes the same
// comparison against a deliberately wrong expectation and must fail.
#pragma once

#include <string>
#include <vector>

namespace gfdr::verify {

struct Check {
    std::string quantity;
    double measured = 0.0, error = 0.0, expected = 0.0;
    double systematic = 0.0; // estimated systematic error, added in quadrature
    double threshold = 0.0;  // |z| above this fails
    bool power = false;      // a power check passes when the comparison fails
    std::string note;        // how the error was measured, what the systematic is

    double z() const;
    bool comparison_fails() const { return !(std::abs(z()) <= threshold); }
    // A NaN or infinity in the inputs means the measurement broke: that fails a power check
    // too, which would otherwise pass on the comparison that cannot hold.
    bool finite() const;
    bool passed() const { return finite() && (power ? comparison_fails() : !comparison_fails()); }
};

// Two-sided z threshold for `checks` comparisons sharing a total false-failure rate
// `false_failure_rate` (Bonferroni), with errors estimated from `dof` degrees of freedom
// (Student t; dof <= 0 means known errors).
double z_threshold(double false_failure_rate, int checks, int dof);

// A table of tab-separated columns with a header line of names (units in the names).
struct Table {
    std::string name; // file name without .tsv
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;
    std::string comment;
};

struct CaseResult {
    std::vector<Check> checks;
    std::vector<Table> tables;
    std::vector<std::string> notes; // systematic errors, scene choices, what was run
    double events = 0.0;            // simulated events in the case
};

bool all_passed(const CaseResult& result);

} // namespace gfdr::verify
