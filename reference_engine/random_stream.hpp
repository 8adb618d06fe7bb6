// Counter-based randomness: Random123's Philox4x64 keyed by (seed, realization), with the
// counter (stream, particle, draw index). A draw depends only on these numbers, never on the
// order in which events or threads ask for it. The integer->double conversion and the samplers
// are our own, because the std:: distributions differ between standard libraries.
#pragma once

#include <Random123/philox.h>

#include <cmath>
#include <cstdint>
#include <numbers>

namespace gfdr {

// Named streams: one per purpose, so that adding draws to one never shifts another.
enum class Stream : std::uint64_t {
    initial_positions = 1,
    initial_velocities = 2,
    thermal_wall = 3
};

struct RandomBits {
    std::uint64_t word[4];
};

class RandomStream {
  public:
    RandomStream(std::uint64_t seed, std::uint64_t realization) : key_{{seed, realization}} {}

    RandomBits bits(Stream stream, std::uint64_t particle, std::uint64_t draw) const {
        const r123::Philox4x64::ctr_type counter{
            {static_cast<std::uint64_t>(stream), particle, draw, 0}};
        const auto out = r123::Philox4x64{}(counter, key_);
        return {{out.v[0], out.v[1], out.v[2], out.v[3]}};
    }

  private:
    r123::Philox4x64::key_type key_;
};

// Uniform double in (0, 1]: the top 53 bits, shifted by one so that log() never sees 0.
inline double uniform_open_closed(std::uint64_t bits) {
    return static_cast<double>((bits >> 11) + 1) * 0x1.0p-53;
}
// Uniform double in [0, 1).
inline double uniform_closed_open(std::uint64_t bits) {
    return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

// Standard normal from two words (Box-Muller, cosine branch).
inline double standard_normal(std::uint64_t bits_a, std::uint64_t bits_b) {
    const double radius = std::sqrt(-2.0 * std::log(uniform_open_closed(bits_a)));
    return radius * std::cos(2.0 * std::numbers::pi * uniform_closed_open(bits_b));
}

// Outgoing normal speed at a thermal wall: p(v) = (m v/kT) exp(-m v^2/2kT), v > 0 (the flux-
// weighted Maxwellian, a Rayleigh law). Inverting its CDF 1 - exp(-m v^2/2kT) = 1 - u gives
// v = sqrt(-2 (kT/m) ln u) with u in (0, 1].
inline double thermal_wall_speed(std::uint64_t bits, double temperature_over_mass) {
    return std::sqrt(-2.0 * temperature_over_mass * std::log(uniform_open_closed(bits)));
}

} // namespace gfdr
