// Bad input (missing or malformed files, inconsistent runs): what `analyze` reports with exit
// code 2. The message names the file (and line) and what was wrong.
#pragma once

#include <stdexcept>

namespace gfdr::analysis {

class InputError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

} // namespace gfdr::analysis
