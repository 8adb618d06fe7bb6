#include "observers.hpp"

#include <cmath>
#include <numbers>

namespace gfdr {

void ProfileAccumulator::record(const Engine& engine) {
    ++samples_;
    engine.for_each_disk([&](double, double z, double vx, double vz) {
        const double bin_real = std::floor(std::max(0.0, z) / bin_width_);
        const std::size_t bin = bin_real >= static_cast<double>(max_bins_ - 1)
                                    ? max_bins_ - 1
                                    : static_cast<std::size_t>(bin_real);
        if (bin >= count_.size()) {
            count_.resize(bin + 1, 0.0);
            vx2_.resize(bin + 1, 0.0);
            vz2_.resize(bin + 1, 0.0);
        }
        count_[bin] += 1.0;
        vx2_[bin] += vx * vx;
        vz2_[bin] += vz * vz;
    });
}

std::vector<ProfileRow> ProfileAccumulator::rows() const {
    std::vector<ProfileRow> rows;
    const double slab_area = bin_width_ * width_ * static_cast<double>(samples_);
    for (std::size_t b = 0; b < count_.size(); ++b) {
        const double n = count_[b];
        const double density = slab_area > 0.0 ? n / slab_area : 0.0;
        const double vx2 = n > 0.0 ? vx2_[b] / n : 0.0, vz2 = n > 0.0 ? vz2_[b] / n : 0.0;
        rows.push_back({(static_cast<double>(b) + 0.5) * bin_width_, density,
                        density * std::numbers::pi / 4.0, 0.5 * (vx2 + vz2), vx2, vz2, n});
    }
    return rows;
}

} // namespace gfdr
