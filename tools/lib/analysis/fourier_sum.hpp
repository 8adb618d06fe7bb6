// Fourier sums of a real sequence on an arbitrary uniform frequency grid,
//   X_j = Σ_{k=0}^{n−1} x_k exp(−i α (j0 + j) k),   j = 0 .. count−1,
// which the step-response transform needs at frequencies λ ω_j that are not DFT bins.
// Bluestein's chirp-z identity jk = (j² + k² − (j−k)²)/2 turns this into one convolution done
// with FFTW: O((n + count) log(n + count)) instead of O(n · count).
#pragma once

#include <complex>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace gfdr::analysis {

class UniformFourierSum {
  public:
    // Plans once for sequences of `length` samples; evaluate() may then be called repeatedly.
    UniformFourierSum(std::size_t length, double phase_step, std::size_t first_index,
                      std::size_t count);
    ~UniformFourierSum();
    UniformFourierSum(const UniformFourierSum&) = delete;
    UniformFourierSum& operator=(const UniformFourierSum&) = delete;

    std::vector<std::complex<double>> evaluate(std::span<const double> x) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// The naive twin: the same sums term by term (tests only; O(n · count)).
std::vector<std::complex<double>> uniform_fourier_sum_direct(std::span<const double> x,
                                                             double phase_step,
                                                             std::size_t first_index,
                                                             std::size_t count);

} // namespace gfdr::analysis
