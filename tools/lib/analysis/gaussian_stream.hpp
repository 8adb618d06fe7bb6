// Standard normal deviates from a seeded Mersenne twister (GSL), for the synthetic generators:
// one stream per seed, the same deviates on every machine.
#pragma once

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cstdint>
#include <memory>
#include <new>

namespace gfdr::analysis {

class GaussianStream {
  public:
    explicit GaussianStream(std::uint64_t seed) : rng_(gsl_rng_alloc(gsl_rng_mt19937)) {
        if (!rng_) throw std::bad_alloc();
        // mt19937 takes 32 bits of seed; fold the upper half in rather than dropping it.
        gsl_rng_set(rng_.get(), static_cast<unsigned long>((seed ^ (seed >> 32)) & 0xffffffffu));
    }
    double next() { return gsl_ran_gaussian_ziggurat(rng_.get(), 1.0); }

  private:
    struct Free {
        void operator()(gsl_rng* r) const { gsl_rng_free(r); }
    };
    std::unique_ptr<gsl_rng, Free> rng_;
};

} // namespace gfdr::analysis
