#include "two_bath_closed_form.hpp"

#include "gsl_errors.hpp"
#include "two_bath_matrices.hpp"

#include <gsl/gsl_integration.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <complex>
#include <functional>
#include <memory>
#include <stdexcept>

namespace gfdr::analysis {

void validate(const TwoBathModel& m) {
    auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
    bool ok = positive(m.mass) && non_negative(m.stiffness) && positive(m.friction) &&
              positive(m.temperature);
    for (const HiddenMode& h : m.hidden)
        ok = ok && positive(h.mass) && non_negative(h.stiffness) && non_negative(h.coupling) &&
             positive(h.friction) && positive(h.temperature) && h.stiffness + h.coupling > 0.0;
    if (!ok)
        throw std::invalid_argument("two-bath model: masses, frictions, temperatures must be > 0, "
                                    "stiffnesses and couplings >= 0, each hidden mode held");
    // The static stiffness seen by x once the hidden modes have relaxed.
    double static_stiffness = m.stiffness;
    for (const HiddenMode& h : m.hidden)
        static_stiffness += h.coupling * h.stiffness / (h.stiffness + h.coupling);
    if (!(static_stiffness > 0.0))
        throw std::invalid_argument("two-bath model: x is not held (no stiffness)");
}

TwoBathModel at_gravity_ratio(const TwoBathModel& model, double lambda) {
    if (!(std::isfinite(lambda) && lambda > 0.0))
        throw std::invalid_argument("at_gravity_ratio: lambda must be > 0");
    TwoBathModel out = model;
    out.stiffness *= lambda * lambda;
    out.friction *= lambda;
    for (HiddenMode& h : out.hidden) {
        h.stiffness *= lambda * lambda;
        h.coupling *= lambda * lambda;
        h.friction *= lambda;
    }
    return out;
}

namespace {

// χ_xx and χ_xi in the note's convention (e^{+iωt}, Im χ_xx = χ'' > 0):
//   χ_xx = 1 / (D_x − Σ k_i² / D_i),  χ_xi = χ_xx k_i / D_i,  D = K + k − m ω² − i γ ω.
struct Responses {
    std::complex<double> xx;
    std::vector<std::complex<double>> xi;
};
Responses responses(const TwoBathModel& m, double omega) {
    const std::complex<double> i(0.0, 1.0);
    std::complex<double> dx = m.stiffness - m.mass * omega * omega - i * m.friction * omega;
    std::vector<std::complex<double>> d;
    for (const HiddenMode& h : m.hidden) {
        dx += h.coupling;
        d.push_back(h.stiffness + h.coupling - h.mass * omega * omega - i * h.friction * omega);
    }
    std::complex<double> denominator = dx;
    for (std::size_t j = 0; j < d.size(); ++j)
        denominator -= m.hidden[j].coupling * m.hidden[j].coupling / d[j];
    Responses r{1.0 / denominator, {}};
    for (std::size_t j = 0; j < d.size(); ++j) r.xi.push_back(r.xx * m.hidden[j].coupling / d[j]);
    return r;
}

} // namespace

ComplexResponse two_bath_response(const TwoBathModel& model, double omega) {
    validate(model);
    const auto r = responses(model, omega);
    return {r.xx.real(), r.xx.imag()};
}

double two_bath_spectrum(const TwoBathModel& model, double omega) {
    validate(model);
    const auto r = responses(model, omega);
    double s = 2.0 * model.friction * model.temperature * std::norm(r.xx);
    for (std::size_t j = 0; j < r.xi.size(); ++j)
        s += 2.0 * model.hidden[j].friction * model.hidden[j].temperature * std::norm(r.xi[j]);
    return s;
}

std::vector<double> two_bath_covariance(const TwoBathModel& model) {
    validate(model);
    const Eigen::MatrixXd c = detail::stationary_covariance(model);
    std::vector<double> out(static_cast<std::size_t>(c.size()));
    for (Eigen::Index r = 0; r < c.rows(); ++r)
        for (Eigen::Index k = 0; k < c.cols(); ++k)
            out[static_cast<std::size_t>(r * c.cols() + k)] = c(r, k);
    return out;
}

double two_bath_effective_temperature(const TwoBathModel& model) {
    validate(model);
    const Eigen::MatrixXd c = detail::stationary_covariance(model);
    const Eigen::Index n = static_cast<Eigen::Index>(model.hidden.size()) + 1;
    return model.mass * c(n, n);
}

double two_bath_fdr_ratio(const TwoBathModel& model, double omega, double temperature) {
    return omega * two_bath_spectrum(model, omega) /
           (2.0 * temperature * two_bath_response(model, omega).imag);
}

namespace {

// ∫_0^high f by QAG on `pieces` equal intervals (a narrow peak inside one long interval could
// be missed by the first estimate).
double integrate(const std::function<double(double)>& f, double high) {
    constexpr int pieces = 256;
    constexpr std::size_t limit = 1000;
    struct Free {
        void operator()(gsl_integration_workspace* w) const { gsl_integration_workspace_free(w); }
    };
    std::unique_ptr<gsl_integration_workspace, Free> workspace(
        gsl_integration_workspace_alloc(limit));
    if (!workspace) throw std::bad_alloc();
    gsl_function function;
    function.function = [](double x, void* p) {
        return (*static_cast<const std::function<double(double)>*>(p))(x);
    };
    function.params = const_cast<std::function<double(double)>*>(&f);
    const GslErrorsAsStatus errors;
    double sum = 0.0;
    for (int k = 0; k < pieces; ++k) {
        double value = 0.0, error = 0.0;
        const int status =
            gsl_integration_qag(&function, high * k / pieces, high * (k + 1) / pieces, 0.0, 1e-10,
                                limit, GSL_INTEG_GAUSS61, workspace.get(), &value, &error);
        if (status != GSL_SUCCESS)
            throw std::runtime_error("two-bath moment: the quadrature did not converge");
        sum += value;
    }
    return sum;
}

} // namespace

double two_bath_response_moment(const TwoBathModel& model, double cutoff) {
    validate(model);
    if (!(std::isfinite(cutoff) && cutoff > 0.0))
        throw std::invalid_argument("two_bath_response_moment: cutoff must be > 0");
    return integrate([&](double w) { return w * responses(model, w).xx.imag(); }, cutoff);
}

double two_bath_fluctuation_moment(const TwoBathModel& model, double temperature, double cutoff) {
    validate(model);
    if (!(std::isfinite(cutoff) && cutoff > 0.0 && std::isfinite(temperature) && temperature > 0.0))
        throw std::invalid_argument("two_bath_fluctuation_moment: cutoff and T must be > 0");
    return integrate(
        [&](double w) { return w * w * two_bath_spectrum(model, w) / (2.0 * temperature); },
        cutoff);
}

std::vector<double> two_bath_autocovariance(const TwoBathModel& model, double dt,
                                            std::size_t count) {
    validate(model);
    const Eigen::MatrixXd a = detail::drift(model);
    const Eigen::MatrixXd step = (a * dt).exp();
    Eigen::MatrixXd propagated = detail::stationary_covariance(model);
    std::vector<double> out;
    for (std::size_t k = 0; k < count; ++k) {
        out.push_back(propagated(0, 0));
        propagated = step * propagated;
    }
    return out;
}

std::vector<double> two_bath_step_mean(const TwoBathModel& after, double force, double dt,
                                       std::size_t count) {
    validate(after);
    const Eigen::MatrixXd a = detail::drift(after);
    const Eigen::MatrixXd step = (a * dt).exp();
    const Eigen::VectorXd equilibrium = detail::equilibrium(after, force);
    // The deviation from the new equilibrium relaxes from −s_F.
    Eigen::VectorXd deviation = -equilibrium;
    std::vector<double> out;
    for (std::size_t k = 0; k < count; ++k) {
        out.push_back(equilibrium(0) + deviation(0));
        deviation = step * deviation;
    }
    return out;
}

} // namespace gfdr::analysis
