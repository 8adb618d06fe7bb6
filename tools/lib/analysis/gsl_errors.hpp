// GSL's default error handler aborts the process; code that checks GSL's status instead turns
// the handler off for its scope.
#pragma once

#include <gsl/gsl_errno.h>

namespace gfdr::analysis {

class GslErrorsAsStatus {
  public:
    GslErrorsAsStatus() : previous_(gsl_set_error_handler_off()) {}
    ~GslErrorsAsStatus() { gsl_set_error_handler(previous_); }
    GslErrorsAsStatus(const GslErrorsAsStatus&) = delete;
    GslErrorsAsStatus& operator=(const GslErrorsAsStatus&) = delete;

  private:
    gsl_error_handler_t* previous_;
};

} // namespace gfdr::analysis
