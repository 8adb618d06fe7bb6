// The two-bath model as a linear stochastic system on s = (x, y_1.., ẋ, ẏ_1..):
//   ds = (A s + f) dt + B dW,  f = (0.., F/M, 0..),  (B Bᵀ)_{vv} = 2 γ_b T_b / m_b² on the
//   diagonal.
// Private to the two-bath sources (Eigen stays out of the public headers).
#pragma once

#include "two_bath_closed_form.hpp"

#include <Eigen/Dense>

namespace gfdr::analysis::detail {

inline Eigen::Index modes(const TwoBathModel& m) {
    return static_cast<Eigen::Index>(m.hidden.size()) + 1;
}

inline Eigen::MatrixXd drift(const TwoBathModel& m) {
    const Eigen::Index n = modes(m);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    a.topRightCorner(n, n) = Eigen::MatrixXd::Identity(n, n);
    double x_stiffness = m.stiffness;
    for (Eigen::Index i = 1; i < n; ++i) {
        const HiddenMode& h = m.hidden[static_cast<std::size_t>(i - 1)];
        x_stiffness += h.coupling;
        a(n + i, i) = -(h.stiffness + h.coupling) / h.mass;
        a(n + i, 0) = h.coupling / h.mass;
        a(n, i) = h.coupling / m.mass;
        a(n + i, n + i) = -h.friction / h.mass;
    }
    a(n, 0) = -x_stiffness / m.mass;
    a(n, n) = -m.friction / m.mass;
    return a;
}

inline Eigen::MatrixXd noise_covariance_rate(const TwoBathModel& m) {
    const Eigen::Index n = modes(m);
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    q(n, n) = 2.0 * m.friction * m.temperature / (m.mass * m.mass);
    for (Eigen::Index i = 1; i < n; ++i) {
        const HiddenMode& h = m.hidden[static_cast<std::size_t>(i - 1)];
        q(n + i, n + i) = 2.0 * h.friction * h.temperature / (h.mass * h.mass);
    }
    return q;
}

// A C + C Aᵀ + B Bᵀ = 0 solved as (1 ⊗ A + A ⊗ 1) vec C = −vec B Bᵀ (small: (2n)² unknowns).
inline Eigen::MatrixXd stationary_covariance(const TwoBathModel& m) {
    const Eigen::MatrixXd a = drift(m);
    const Eigen::Index d = a.rows();
    const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(d, d);
    Eigen::MatrixXd kron = Eigen::MatrixXd::Zero(d * d, d * d);
    for (Eigen::Index i = 0; i < d; ++i)
        for (Eigen::Index j = 0; j < d; ++j) {
            kron.block(i * d, j * d, d, d) += identity(i, j) * a;
            kron.block(i * d, j * d, d, d) += a(i, j) * identity;
        }
    const Eigen::MatrixXd q = noise_covariance_rate(m);
    const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(q.data(), d * d);
    const Eigen::VectorXd vec = kron.fullPivLu().solve(rhs);
    const Eigen::MatrixXd c = Eigen::Map<const Eigen::MatrixXd>(vec.data(), d, d);
    return 0.5 * (c + c.transpose()); // symmetric up to roundoff
}

// The state at rest under a constant force F on x: A s + f = 0.
inline Eigen::VectorXd equilibrium(const TwoBathModel& m, double force) {
    const Eigen::MatrixXd a = drift(m);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(a.rows());
    f(modes(m)) = force / m.mass;
    return a.fullPivLu().solve(-f);
}

} // namespace gfdr::analysis::detail
