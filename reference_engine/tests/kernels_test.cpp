// Each event kernel against its closed-form answer.
#include "reference_engine/kernels.hpp"
#include "reference_engine/random_stream.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace gfdr {
namespace {

constexpr double eps = 2.220446049250313e-16;

TEST(PairContact, HeadOn) {
    // Centres 3 apart closing at speed 2: contact when the gap of 2 (3 - sigma) is closed.
    EXPECT_DOUBLE_EQ(pair_contact_time(3.0, 0.0, -2.0, 0.0, 1.0), 1.0);
    EXPECT_DOUBLE_EQ(pair_contact_time(0.0, -5.0, 0.0, 0.5, 1.0), 8.0);
}

TEST(PairContact, OffsetImpactParameter) {
    // dr = (d, b), dv = (-v, 0): contact when (d - v t)^2 + b^2 = 1, t = (d - sqrt(1 - b^2))/v.
    const double d = 4.0, b = 0.6, v = 0.5;
    EXPECT_NEAR(pair_contact_time(d, b, -v, 0.0, 1.0), (d - std::sqrt(1 - b * b)) / v,
                8 * eps * d / v);
}

TEST(PairContact, MissAndGrazing) {
    EXPECT_EQ(pair_contact_time(4.0, 1.5, -1.0, 0.0, 1.0), never); // impact parameter > sigma
    EXPECT_EQ(pair_contact_time(4.0, 1.0, -1.0, 0.0, 1.0), never); // exactly tangent: no impact
    EXPECT_EQ(pair_contact_time(4.0, 0.0, 1.0, 0.0, 1.0), never);  // receding
    EXPECT_EQ(pair_contact_time(4.0, 0.0, 0.0, 1.0, 1.0), never);  // sliding sideways
}

TEST(PairContact, NearTangentIsBackwardStable) {
    // Impact parameter b = 1 - 1e-12: t = d - sqrt(1 - b^2) is ill-conditioned in b, with
    // relative condition number kappa = b^2 / (t sqrt(1 - b^2)) ~ 3.5e5. A backward-stable
    // kernel is within a few kappa * eps of the exact answer (computed in long double).
    const double d = 2.0, b = 1.0 - 1e-12;
    const long double bl = b;
    const long double exact = d - std::sqrt((1.0L - bl) * (1.0L + bl));
    const double kappa =
        static_cast<double>(bl * bl / (exact * std::sqrt((1.0L - bl) * (1.0L + bl))));
    const double t = pair_contact_time(d, b, -1.0, 0.0, 1.0);
    EXPECT_NEAR(t, static_cast<double>(exact), 4 * kappa * eps * static_cast<double>(exact));
    // Just outside tangency it misses.
    EXPECT_EQ(pair_contact_time(d, 1.0 + 1e-12, -1.0, 0.0, 1.0), never);
}

TEST(PairContact, TinyRelativeSpeedFarApart) {
    // Large dr, tiny dv: the root gap/(-b + sqrt(disc)) keeps relative precision.
    const double t = pair_contact_time(1e6 + 1.0, 0.0, -1e-9, 0.0, 1.0);
    EXPECT_NEAR(t, 1e15, 1e15 * 8 * eps);
}

TEST(PairContact, OverlappedApproachingCollidesNow) {
    EXPECT_EQ(pair_contact_time(1.0 - 1e-13, 0.0, -1.0, 0.0, 1.0), 0.0);
    EXPECT_EQ(pair_contact_time(0.5, 0.5, -1.0, -1.0, 1.0), 0.0);
}

TEST(PairContact, OverlappedRecedingHasNoEvent) {
    EXPECT_EQ(pair_contact_time(1.0 - 1e-13, 0.0, 1.0, 0.0, 1.0), never);
    EXPECT_EQ(pair_contact_time(0.5, 0.5, 1.0, 0.0, 1.0), never);
}

TEST(PairContact, NeverNegative) {
    for (double dx : {1.0 + 1e-15, 1.0, 1.0 - 1e-15, 1.5})
        for (double dvx : {-1.0, -1e-8, -1e8})
            EXPECT_GE(pair_contact_time(dx, 0.0, dvx, 0.0, 1.0), 0.0);
}

TEST(FallTime, ParabolaClosedForm) {
    // z(t) = h + vz t - g t^2 / 2 reaches 0 at t = (vz + sqrt(vz^2 + 2 g h)) / g.
    const double g = 1e-3;
    for (double vz : {2.0, 0.0, -2.0}) {
        for (double h : {0.0, 1.0, 300.0}) {
            // Reference in long double (the naive formula cancels for vz < 0 in double).
            const long double vl = vz, hl = h, gl = g;
            const double expected =
                static_cast<double>((vl + std::sqrt(vl * vl + 2 * gl * hl)) / gl);
            const double t = fall_time(h, vz, g);
            if (expected == 0.0)
                EXPECT_EQ(t, 0.0);
            else
                EXPECT_NEAR(t, expected, 64 * eps * expected);
            EXPECT_NEAR(h + vz * t - 0.5 * g * t * t, 0.0,
                        64 * eps * std::max(1.0, h + vz * vz / g));
        }
    }
}

TEST(FallTime, FastDownwardDiskHasNoCancellation) {
    // vz = -1e4, g = 1e-3, h = 1e-6: the naive (vz + sqrt(vz^2 + 2gh))/g cancels to 0; the
    // exact root is ~ h/|vz| = 1e-10 (next term: g h^2 / 2 |vz|^3, negligible).
    const double t = fall_time(1e-6, -1e4, 1e-3);
    EXPECT_NEAR(t, 1e-10, 1e-10 * 8 * eps);
}

TEST(FallTime, ZeroGravity) {
    EXPECT_DOUBLE_EQ(fall_time(3.0, -1.5, 0.0), 2.0);
    EXPECT_EQ(fall_time(3.0, 1.5, 0.0), never);
}

TEST(FallTime, SlightlyBelowTargetIsNow) {
    EXPECT_EQ(fall_time(-1e-15, -1.0, 0.1), 0.0);
    // Moving up from just below the target: it comes back after the full flight 2 vz / g.
    EXPECT_NEAR(fall_time(-1e-15, 1.0, 0.1), 20.0, 1e-12);
}

TEST(RiseTime, TurningPointBelowTarget) {
    // Apex height vz^2/2g = 0.5 < 1: never reaches.
    EXPECT_EQ(rise_time(1.0, 1.0, 1.0), never);
    // Apex exactly... just above: reaches at the smaller root (vz - sqrt(vz^2 - 2 g d))/g.
    const double vz = 1.0, g = 1.0, d = 0.375;
    EXPECT_NEAR(rise_time(d, vz, g), (vz - std::sqrt(vz * vz - 2 * g * d)) / g, 8 * eps);
    EXPECT_EQ(rise_time(1.0, -1.0, 1.0), never); // moving down
    EXPECT_DOUBLE_EQ(rise_time(2.0, 4.0, 0.0), 0.5);
}

TEST(RiseTime, WithoutGravitySameBitsAsTheGeneralRoot) {
    // rise / vz at g = 0 skips the square root of the general 2 rise / (vz + sqrt(vz^2)): the
    // same double, since sqrt(fl(vz^2)) = vz exactly, so scenes without gravity keep their
    // trajectories bit for bit. Random rises and speeds over many decades.
    const RandomStream random(11, 0);
    for (std::uint64_t k = 0; k < 100000; ++k) {
        const RandomBits bits = random.bits(Stream::initial_velocities, k, 0);
        const double rise =
            std::ldexp(1.0 + double(bits.word[0] >> 11) * 0x1p-53, int(bits.word[1] % 60) - 30);
        const double vz =
            std::ldexp(1.0 + double(bits.word[2] >> 11) * 0x1p-53, int(bits.word[3] % 60) - 30);
        const double general = 2.0 * rise / (vz + std::sqrt(vz * vz));
        ASSERT_EQ(rise_time(rise, vz, 0.0), general) << "rise " << rise << " vz " << vz;
    }
}

TEST(RiseTime, SmallRiseNoCancellation) {
    // d = 1e-9, vz = 1, g = 1: the smaller root ~ d / vz; the naive form cancels.
    EXPECT_NEAR(rise_time(1e-9, 1.0, 1.0), 1e-9 * (1 + 0.5e-9), 1e-9 * 8 * eps);
}

TEST(CellExit, LinearAndParabolicWithTurningPoint) {
    EXPECT_DOUBLE_EQ(linear_exit_time(0.25, 0.5, 0.0, 1.0), 1.5);
    EXPECT_DOUBLE_EQ(linear_exit_time(0.25, -0.5, 0.0, 1.0), 0.5);
    EXPECT_EQ(linear_exit_time(0.25, 0.0, 0.0, 1.0), never);
    // Vertical: a disk at z = 5.5 in the row [5, 6) moving up at 0.5 under g = 1 turns at
    // 5.625 < 6 and leaves through the bottom edge at t = (0.5 + sqrt(0.25 + 1)) / 1.
    const double up = rise_time(6.0 - 5.5, 0.5, 1.0), down = fall_time(5.5 - 5.0, 0.5, 1.0);
    EXPECT_EQ(up, never);
    EXPECT_NEAR(down, 0.5 + std::sqrt(1.25), 8 * eps);
}

// From the centre, the radius over the speed; off centre, |o + v t| = rho at the root, for both
// signs of o.v (the two forms of the root), and outside already: now.
TEST(CircleExit, ClosedFormsBothSignsAndOutside) {
    EXPECT_DOUBLE_EQ(circle_exit_time(0.0, 0.0, 3.0, 4.0, 0.5), 0.1);
    for (const double sign : {1.0, -1.0}) {
        const double ox = 0.2 * sign, oz = -0.1, vx = 1.5, vz = 0.7;
        const double t = circle_exit_time(ox, oz, vx, vz, 0.3);
        EXPECT_GT(t, 0.0);
        EXPECT_NEAR(std::hypot(ox + vx * t, oz + vz * t), 0.3, 1e-15);
    }
    EXPECT_EQ(circle_exit_time(0.1, 0.1, 1.0, 0.0, 0.0), 0.0);
    EXPECT_EQ(circle_exit_time(0.1, 0.1, 0.0, 0.0, 0.3), never);
}

TEST(CollisionRule, RestitutionMomentumEnergy) {
    // Disk j at dr from i, relative velocity dv: after the impulse the normal relative speed
    // is -r times the incoming one, the tangential one is unchanged, momentum is conserved,
    // and the energy lost is (1 - r^2)/4 (dv.n)^2.
    const double dx = 0.6, dz = 0.8; // unit distance
    const double vi[2] = {0.3, -0.2}, vj[2] = {-1.1, -0.9};
    for (double r : {1.0, 0.99, 0.5, 0.01}) {
        const double dvx = vj[0] - vi[0], dvz = vj[1] - vi[1];
        const auto result = collision_impulse(dx, dz, dvx, dvz, r);
        const double vi_x = vi[0] + result.dvx_i, vi_z = vi[1] + result.dvz_i;
        const double vj_x = vj[0] - result.dvx_i, vj_z = vj[1] - result.dvz_i;
        const double vn_before = dvx * dx + dvz * dz;
        const double vn_after = (vj_x - vi_x) * dx + (vj_z - vi_z) * dz;
        const double vt_before = -dvx * dz + dvz * dx,
                     vt_after = -(vj_x - vi_x) * dz + (vj_z - vi_z) * dx;
        EXPECT_NEAR(vn_after, -r * vn_before, 8 * eps);
        EXPECT_NEAR(vt_after, vt_before, 8 * eps);
        EXPECT_NEAR(vi_x + vj_x, vi[0] + vj[0], 4 * eps);
        EXPECT_NEAR(vi_z + vj_z, vi[1] + vj[1], 4 * eps);
        const double e_before =
            0.5 * (vi[0] * vi[0] + vi[1] * vi[1] + vj[0] * vj[0] + vj[1] * vj[1]);
        const double e_after = 0.5 * (vi_x * vi_x + vi_z * vi_z + vj_x * vj_x + vj_z * vj_z);
        EXPECT_NEAR(e_before - e_after, 0.25 * (1 - r * r) * vn_before * vn_before, 16 * eps);
        EXPECT_DOUBLE_EQ(result.normal_speed, vn_before);
    }
    // Receding: no change.
    const auto none = collision_impulse(1.0, 0.0, 1.0, 0.0, 0.5);
    EXPECT_EQ(none.dvx_i, 0.0);
    EXPECT_EQ(none.dvz_i, 0.0);
}

// Kolmogorov-Smirnov statistic of samples against a CDF.
template <class Cdf>
double ks_statistic(std::vector<double> samples, Cdf cdf) {
    std::sort(samples.begin(), samples.end());
    double d = 0.0;
    const double n = static_cast<double>(samples.size());
    for (std::size_t k = 0; k < samples.size(); ++k) {
        const double f = cdf(samples[k]);
        d = std::max({d, f - k / n, (k + 1) / n - f});
    }
    return d;
}

// KS critical value at false-failure rate 1e-4: sqrt(-ln(alpha/2)/2) / sqrt(n) = 2.23 / sqrt(n).
double ks_critical(std::size_t n) {
    return std::sqrt(-std::log(0.5e-4) / 2.0) / std::sqrt(double(n));
}

std::vector<double> thermal_wall_sample(double temperature, std::size_t n) {
    const RandomStream random(7, 0);
    std::vector<double> speeds;
    for (std::size_t k = 0; k < n; ++k)
        speeds.push_back(thermal_wall_speed(
            random.bits(Stream::thermal_wall, k % 97, k / 97).word[0], temperature));
    return speeds;
}

TEST(ThermalWall, SamplerFitsItsDistribution) {
    // p(v) = (m v / kT) exp(-m v^2 / 2kT): CDF 1 - exp(-v^2 / 2T) (m = 1).
    const double temperature = 1.7;
    const auto speeds = thermal_wall_sample(temperature, 200000);
    const double d =
        ks_statistic(speeds, [&](double v) { return 1 - std::exp(-v * v / (2 * temperature)); });
    EXPECT_LT(d, ks_critical(speeds.size()));
    // Power: the same samples against the law at a 2% wrong temperature fail.
    const double wrong = ks_statistic(
        speeds, [&](double v) { return 1 - std::exp(-v * v / (2 * 1.02 * temperature)); });
    EXPECT_GT(wrong, ks_critical(speeds.size()));
}

TEST(Random, NormalSamplerFitsGaussian) {
    const RandomStream random(3, 5);
    std::vector<double> x;
    for (std::uint64_t k = 0; k < 200000; ++k) {
        const RandomBits b = random.bits(Stream::initial_velocities, k, 0);
        x.push_back(standard_normal(b.word[0], b.word[1]));
    }
    const auto phi = [](double v) { return 0.5 * std::erfc(-v / std::sqrt(2.0)); };
    EXPECT_LT(ks_statistic(x, phi), ks_critical(x.size()));
    const auto shifted = [&](double v) { return phi(v - 0.02); };
    EXPECT_GT(ks_statistic(x, shifted), ks_critical(x.size()));
}

TEST(Random, DrawsDependOnlyOnTheirKey) {
    const RandomStream a(1, 2), b(1, 2), c(1, 3);
    EXPECT_EQ(a.bits(Stream::thermal_wall, 4, 9).word[0],
              b.bits(Stream::thermal_wall, 4, 9).word[0]);
    EXPECT_NE(a.bits(Stream::thermal_wall, 4, 9).word[0],
              c.bits(Stream::thermal_wall, 4, 9).word[0]);
    EXPECT_NE(a.bits(Stream::thermal_wall, 4, 9).word[0],
              a.bits(Stream::thermal_wall, 4, 10).word[0]);
    EXPECT_GT(uniform_open_closed(0), 0.0);
    EXPECT_EQ(uniform_open_closed(~0ull), 1.0);
    EXPECT_LT(uniform_closed_open(~0ull), 1.0);
}

} // namespace
} // namespace gfdr
