#include "fourier_sum.hpp"

#include "fftw_buffer.hpp"

#include <cmath>
#include <stdexcept>

namespace gfdr::analysis {

using detail::FftwBuffer;
using detail::FftwPlan;

struct UniformFourierSum::Impl {
    std::size_t length;
    std::size_t count;
    std::size_t fft_length;
    std::vector<std::complex<double>> premultiply;  // e^{−iα j0 k} e^{−iα k²/2}
    std::vector<std::complex<double>> postmultiply; // e^{−iα j²/2} / fft_length
    FftwBuffer<fftw_complex> work;
    FftwBuffer<fftw_complex> chirp_spectrum; // FFT of b_m = e^{+iα m²/2}, m ∈ (−n, count)
    FftwPlan forward;
    FftwPlan backward;

    Impl(std::size_t n, std::size_t cnt, std::size_t l)
        : length(n), count(cnt), fft_length(l), work(l), chirp_spectrum(l),
          forward(fftw_plan_dft_1d(static_cast<int>(l), work.data(), work.data(), FFTW_FORWARD,
                                   FFTW_ESTIMATE)),
          backward(fftw_plan_dft_1d(static_cast<int>(l), work.data(), work.data(), FFTW_BACKWARD,
                                    FFTW_ESTIMATE)) {}
};

namespace {
// e^{i sign·θ} for θ = α x. The chirp phases α m²/2 reach 1e5 rad and more, where a double
// product carries ~1e-11 rad of roundoff; forming and reducing θ mod 2π in long double (x87
// extended precision on x86-64) keeps the phase error near 1e-16 rad.
std::complex<double> phase_factor(double alpha, long double x, double sign) {
    constexpr long double two_pi = 6.283185307179586476925286766559005768L;
    const long double theta = std::fmod(static_cast<long double>(alpha) * x, two_pi);
    return std::polar(1.0, sign * static_cast<double>(theta));
}
// e^{i sign α m²/2}, m² exact (m < 2^32).
std::complex<double> chirp(double alpha, std::size_t m, double sign) {
    const long double m_l = static_cast<long double>(m);
    return phase_factor(alpha, 0.5L * m_l * m_l, sign);
}
} // namespace

UniformFourierSum::UniformFourierSum(std::size_t length, double phase_step, std::size_t first_index,
                                     std::size_t count) {
    if (length == 0 || count == 0)
        throw std::invalid_argument("UniformFourierSum: length and count must be > 0");
    if (!std::isfinite(phase_step))
        throw std::invalid_argument("UniformFourierSum: phase step must be finite");
    const std::size_t fft_length = detail::fast_fft_length(length + count - 1);
    impl_ = std::make_unique<Impl>(length, count, fft_length);
    Impl& s = *impl_;

    s.premultiply.resize(length);
    const std::size_t j0 = first_index;
    for (std::size_t k = 0; k < length; ++k)
        s.premultiply[k] = phase_factor(phase_step, static_cast<long double>(j0) * k, -1) *
                           chirp(phase_step, k, -1);
    s.postmultiply.resize(count);
    for (std::size_t j = 0; j < count; ++j)
        s.postmultiply[j] = chirp(phase_step, j, -1) / static_cast<double>(fft_length);

    // b_m for m = 0 .. count−1 at index m, and for m = −1 .. −(n−1) wrapped to fft_length + m.
    for (std::size_t i = 0; i < fft_length; ++i) s.work[i][0] = s.work[i][1] = 0.0;
    for (std::size_t m = 0; m < count; ++m) {
        const std::complex<double> b = chirp(phase_step, m, +1);
        s.work[m][0] = b.real();
        s.work[m][1] = b.imag();
    }
    for (std::size_t m = 1; m < length; ++m) {
        const std::complex<double> b = chirp(phase_step, m, +1);
        s.work[fft_length - m][0] = b.real();
        s.work[fft_length - m][1] = b.imag();
    }
    s.forward.execute();
    for (std::size_t i = 0; i < fft_length; ++i) {
        s.chirp_spectrum[i][0] = s.work[i][0];
        s.chirp_spectrum[i][1] = s.work[i][1];
    }
}

UniformFourierSum::~UniformFourierSum() = default;

std::vector<std::complex<double>> UniformFourierSum::evaluate(std::span<const double> x) const {
    const Impl& s = *impl_;
    if (x.size() != s.length)
        throw std::invalid_argument(
            "UniformFourierSum::evaluate: sequence length differs from plan");
    for (std::size_t k = 0; k < s.length; ++k) {
        const std::complex<double> a = x[k] * s.premultiply[k];
        s.work[k][0] = a.real();
        s.work[k][1] = a.imag();
    }
    for (std::size_t k = s.length; k < s.fft_length; ++k) s.work[k][0] = s.work[k][1] = 0.0;
    s.forward.execute();
    for (std::size_t i = 0; i < s.fft_length; ++i) {
        const std::complex<double> p =
            std::complex<double>(s.work[i][0], s.work[i][1]) *
            std::complex<double>(s.chirp_spectrum[i][0], s.chirp_spectrum[i][1]);
        s.work[i][0] = p.real();
        s.work[i][1] = p.imag();
    }
    s.backward.execute();
    std::vector<std::complex<double>> out(s.count);
    for (std::size_t j = 0; j < s.count; ++j)
        out[j] = std::complex<double>(s.work[j][0], s.work[j][1]) * s.postmultiply[j];
    return out;
}

std::vector<std::complex<double>> uniform_fourier_sum_direct(std::span<const double> x,
                                                             double phase_step,
                                                             std::size_t first_index,
                                                             std::size_t count) {
    std::vector<std::complex<double>> out(count);
    for (std::size_t j = 0; j < count; ++j) {
        std::complex<long double> sum = 0.0L;
        for (std::size_t k = 0; k < x.size(); ++k) {
            const std::complex<double> e =
                phase_factor(phase_step, static_cast<long double>(first_index + j) * k, -1);
            sum += static_cast<long double>(x[k]) * std::complex<long double>(e.real(), e.imag());
        }
        out[j] =
            std::complex<double>(static_cast<double>(sum.real()), static_cast<double>(sum.imag()));
    }
    return out;
}

} // namespace gfdr::analysis
