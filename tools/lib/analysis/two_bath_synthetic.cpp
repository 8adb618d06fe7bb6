#include "two_bath_synthetic.hpp"
#include "gaussian_stream.hpp"

#include "two_bath_matrices.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace gfdr::analysis {
namespace {

// R with R Rᵀ = S for a symmetric positive semidefinite S: V diag(√λ) from its eigenvalues
// (λ < 0 from roundoff set to 0). Unlike Cholesky it does not fail where the position noise
// of a short interval (∝ Δ³) is tiny against the velocity noise.
Eigen::MatrixXd symmetric_root(const Eigen::MatrixXd& s) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(s);
    const Eigen::VectorXd root = eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    return eigen.eigenvectors() * root.asDiagonal();
}

std::vector<double> row_major(const Eigen::MatrixXd& m) {
    std::vector<double> out;
    for (Eigen::Index r = 0; r < m.rows(); ++r)
        for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(m(r, c));
    return out;
}

} // namespace

TwoBathUpdate two_bath_update(const TwoBathModel& model, double force, double dt) {
    validate(model);
    if (!(std::isfinite(dt) && dt > 0.0))
        throw std::invalid_argument("two_bath_update: sample interval must be finite and > 0");
    const Eigen::MatrixXd phi = (detail::drift(model) * dt).exp();
    const Eigen::MatrixXd c = detail::stationary_covariance(model);
    const Eigen::MatrixXd q = c - phi * c * phi.transpose();
    TwoBathUpdate u;
    u.dimension = static_cast<std::size_t>(phi.rows());
    u.transition = row_major(phi);
    u.noise_root = row_major(symmetric_root(0.5 * (q + q.transpose())));
    const Eigen::VectorXd equilibrium = detail::equilibrium(model, force);
    u.equilibrium.assign(equilibrium.data(), equilibrium.data() + equilibrium.size());
    return u;
}

std::vector<double> draw_two_bath_state(const TwoBathModel& model, std::uint64_t seed) {
    validate(model);
    const Eigen::MatrixXd root = symmetric_root(detail::stationary_covariance(model));
    GaussianStream noise(seed);
    Eigen::VectorXd xi(root.cols());
    for (Eigen::Index i = 0; i < xi.size(); ++i) xi(i) = noise.next();
    const Eigen::VectorXd s = root * xi;
    return {s.data(), s.data() + s.size()};
}

std::vector<std::vector<double>> simulate_two_bath(const TwoBathUpdate& u,
                                                   const std::vector<double>& start,
                                                   std::size_t samples, std::uint64_t seed) {
    const std::size_t d = u.dimension;
    if (start.size() != d) throw std::invalid_argument("simulate_two_bath: start of wrong size");
    GaussianStream noise(seed);
    std::vector<std::vector<double>> out;
    out.reserve(samples);
    std::vector<double> deviation(d), xi(d);
    if (samples > 0) out.push_back(start);
    for (std::size_t n = 1; n < samples; ++n) {
        const std::vector<double>& s = out.back();
        for (std::size_t i = 0; i < d; ++i) deviation[i] = s[i] - u.equilibrium[i];
        for (double& v : xi) v = noise.next();
        std::vector<double> next(d);
        for (std::size_t i = 0; i < d; ++i) {
            double v = u.equilibrium[i];
            for (std::size_t j = 0; j < d; ++j)
                v += u.transition[i * d + j] * deviation[j] + u.noise_root[i * d + j] * xi[j];
            next[i] = v;
        }
        out.push_back(std::move(next));
    }
    return out;
}

} // namespace gfdr::analysis
