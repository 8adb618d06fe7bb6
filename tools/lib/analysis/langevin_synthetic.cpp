#include "langevin_synthetic.hpp"
#include "gaussian_stream.hpp"

#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace gfdr::analysis {

namespace {

// Owns a fixed Gauss–Legendre table.
class GaussLegendreTable {
  public:
    explicit GaussLegendreTable(std::size_t points)
        : table_(gsl_integration_glfixed_table_alloc(points)), points_(points) {
        if (!table_) throw std::bad_alloc();
    }
    std::size_t size() const { return points_; }
    void node(double a, double b, std::size_t i, double& x, double& w) const {
        gsl_integration_glfixed_point(a, b, i, &x, &w, table_.get());
    }

  private:
    struct Free {
        void operator()(gsl_integration_glfixed_table* t) const {
            gsl_integration_glfixed_table_free(t);
        }
    };
    std::unique_ptr<gsl_integration_glfixed_table, Free> table_;
    std::size_t points_;
};

std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

// Advances x to the next sample: x ← x* + Φ (x − x*) + L ξ.
void advance(const ExactUpdate& u, double equilibrium_height, GaussianStream& noise, double& z,
             double& v) {
    const double dz = z - equilibrium_height;
    const double xi_1 = noise.next();
    const double xi_2 = noise.next();
    const double z_new =
        equilibrium_height + u.transition.zz * dz + u.transition.zv * v + u.chol_zz * xi_1;
    const double v_new =
        u.transition.vz * dz + u.transition.vv * v + u.chol_vz * xi_1 + u.chol_vv * xi_2;
    z = z_new;
    v = v_new;
}

} // namespace

ExactUpdate exact_update(const LangevinOscillator& o, double dt) {
    validate(o);
    if (!(std::isfinite(dt) && dt > 0.0))
        throw std::invalid_argument("exact_update: sample interval must be finite and > 0");
    ExactUpdate u;
    u.transition = propagator(o, dt);

    // Panels no longer than 1/(2 · fastest rate): the integrand is entire and varies on the
    // scale 1/max(Ω, μ), so 20-point Gauss–Legendre per panel is exact to roundoff.
    const double fastest_rate = std::max(o.angular_frequency, o.friction);
    const std::size_t panels =
        static_cast<std::size_t>(std::ceil(std::max(1.0, 2.0 * fastest_rate * dt)));
    const GaussLegendreTable table(20);
    double zz = 0.0, zv = 0.0, vv = 0.0;
    for (std::size_t p = 0; p < panels; ++p) {
        const double a = dt * static_cast<double>(p) / static_cast<double>(panels);
        const double b = dt * static_cast<double>(p + 1) / static_cast<double>(panels);
        for (std::size_t i = 0; i < table.size(); ++i) {
            double s = 0.0, w = 0.0;
            table.node(a, b, i, s, w);
            const Propagator e = propagator(o, s);
            zz += w * e.zv * e.zv;
            zv += w * e.zv * e.vv;
            vv += w * e.vv * e.vv;
        }
    }
    const double intensity = velocity_noise_intensity(o);
    u.cov_zz = intensity * zz;
    u.cov_zv = intensity * zv;
    u.cov_vv = intensity * vv;

    u.chol_zz = std::sqrt(u.cov_zz);
    u.chol_vz = u.cov_zv / u.chol_zz;
    // Σ_vv − Σ_zv²/Σ_zz is the conditional variance of v given z; positive by Cauchy–Schwarz
    // (φ_z and φ_v are not proportional), clamp only against roundoff.
    u.chol_vv = std::sqrt(std::max(0.0, u.cov_vv - u.chol_vz * u.chol_vz));
    return u;
}

PhaseSpaceSeries simulate_stationary(const LangevinOscillator& o, double dt, std::size_t samples,
                                     std::uint64_t seed) {
    GravityStepExperiment experiment{o, o, 0.0};
    return simulate_gravity_step(experiment, dt, samples, 0, seed);
}

PhaseSpaceSeries simulate_gravity_step(const GravityStepExperiment& e, double dt,
                                       std::size_t pre_step_samples, std::size_t post_step_samples,
                                       std::uint64_t seed) {
    validate(e.before);
    validate(e.after);
    const ExactUpdate before = exact_update(e.before, dt);
    const ExactUpdate after = exact_update(e.after, dt);
    // Under the constant force −MΔg the equilibrium height moves to −Δg/Ω² (after).
    const double shifted_equilibrium =
        -e.delta_g / (e.after.angular_frequency * e.after.angular_frequency);

    GaussianStream noise(seed);
    const std::size_t total = pre_step_samples + post_step_samples;
    PhaseSpaceSeries out;
    out.height.resize(total);
    out.velocity.resize(total);
    if (total == 0) return out;

    double z = std::sqrt(height_variance(e.before)) * noise.next();
    double v = std::sqrt(velocity_variance(e.before)) * noise.next();
    out.height[0] = z;
    out.velocity[0] = v;
    for (std::size_t n = 1; n < total; ++n) {
        // The step is at sample pre_step_samples: intervals ending at or before it use the
        // old dynamics, later ones the new.
        if (n <= pre_step_samples)
            advance(before, 0.0, noise, z, v);
        else
            advance(after, shifted_equilibrium, noise, z, v);
        out.height[n] = z;
        out.velocity[n] = v;
    }
    return out;
}

std::uint64_t stream_seed(std::uint64_t base_seed, std::uint64_t realization,
                          std::uint64_t stream) {
    return splitmix64(splitmix64(splitmix64(base_seed) ^ realization) ^ stream);
}

} // namespace gfdr::analysis
