// Long-run statistics of a column from two engines (different trajectories, same physics):
// the mean K and Z of independent runs after a transient, and Welch's t of their difference.
#pragma once

#include "reference_engine/engine.hpp"

#include <cmath>
#include <utility>
#include <vector>

namespace gfdr::test {

struct RunMeans {
    std::vector<double> k, z; // one per run
};

// The mean K and Z of `runs` independent runs of the scene (seeds seed, seed + 1, ...): each
// leaves the column's transient (50 time units), then samples every unit for 150. Blocks of one
// long run would not do: the strongly inelastic column keeps memory far longer than a block
// (over 200 seeds such block errors understated the spread of Welch's t five times).
inline RunMeans long_run_means(const Scene& scene, bool oracle, int runs = 10) {
    RunMeans out;
    for (int r = 0; r < runs; ++r) {
        Scene run = scene;
        run.seed = scene.seed + static_cast<std::uint64_t>(r);
        Engine engine(run, EngineOptions{oracle});
        engine.advance_to(50.0);
        double k = 0, z = 0;
        for (int s = 0; s < 150; ++s) {
            engine.advance_to(engine.time() + 1.0);
            const SystemSample sample = engine.sample();
            k += sample.K / 150;
            z += sample.Z / 150;
        }
        out.k.push_back(k);
        out.z.push_back(z);
    }
    return out;
}

struct WelchT {
    double t = 0.0, dof = 0.0;
};

// Welch's t of mean(a) - mean(b) with its Welch-Satterthwaite degrees of freedom.
inline WelchT welch_t(const std::vector<double>& a, const std::vector<double>& b) {
    auto mean_var = [](const std::vector<double>& v) {
        const double n = static_cast<double>(v.size());
        double m = 0, var = 0;
        for (const double x : v) m += x / n;
        for (const double x : v) var += (x - m) * (x - m) / (n - 1);
        return std::pair{m, var / n}; // the mean and its variance
    };
    const auto [ma, va] = mean_var(a);
    const auto [mb, vb] = mean_var(b);
    const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
    return {(ma - mb) / std::sqrt(va + vb),
            (va + vb) * (va + vb) / (va * va / (na - 1) + vb * vb / (nb - 1))};
}

// Welch's t of K and of Z between the two engines' runs.
inline std::pair<WelchT, WelchT> long_run_scores(const Scene& a, bool a_oracle, const Scene& b,
                                                 bool b_oracle) {
    const RunMeans x = long_run_means(a, a_oracle), y = long_run_means(b, b_oracle);
    return {welch_t(x.k, y.k), welch_t(x.z, y.z)};
}

// |t| threshold of the unit test: at Welch's ~14 degrees of freedom (two sets of 10 runs; 14.2
// on average over the 200 seeds of long_run_calibration_test, label calibration, where t spread
// as Student's: sd 1.14 for K, 1.06 for Z, against 1.08 +- 0.05) the two-sided tail beyond 5 is
// 1.9e-4 per score, 3.7e-4 for the pair.
constexpr double long_run_threshold = 5.0;

} // namespace gfdr::test
