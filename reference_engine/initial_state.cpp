#include "initial_state.hpp"

#include "errors.hpp"
#include "random_stream.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace gfdr {

// Positions: the band is cut into a rectangular lattice of sites spaced s_x, s_z >= 1 (as
// coarse as N allows); N sites are drawn without replacement and each disk is displaced from
// its site uniformly within +-(s-1)/2 per axis. Disks on distinct sites are then at least one
// diameter apart: no overlap by construction, and no rejection loop that could hang.
DiskArrays random_initial_state(const Scene& scene) {
    const auto n = static_cast<std::uint64_t>(scene.particles);
    const double bottom = 0.5, top = initial_band_top(scene);
    const double height = top - bottom;
    const double area_per_disk = scene.width * height / static_cast<double>(n);
    const double target_spacing = std::max(1.0, std::sqrt(area_per_disk));
    // Site rows must fit in the band: z from bottom to top inclusive with spacing >= 1.
    const auto max_rows = static_cast<std::uint64_t>(std::floor(height)) + 1;
    auto columns =
        static_cast<std::uint64_t>(std::max(1.0, std::floor(scene.width / target_spacing)));
    if ((n + columns - 1) / columns > max_rows) columns = (n + max_rows - 1) / max_rows;
    const double spacing_x = scene.width / static_cast<double>(columns);
    const std::uint64_t rows = (n + columns - 1) / columns;
    if (spacing_x < 1.0 || rows > max_rows)
        throw ConfigError(
            scene.source + ": system.particles = " + std::to_string(n) +
            ": cannot place that many disks without overlap in the initial band " +
            "(valid range [1, " +
            std::to_string(static_cast<std::uint64_t>(std::floor(scene.width)) * max_rows) +
            "]); lower initial.area_fraction or the number of disks");
    const double spacing_z =
        rows > 1 ? std::min(height / static_cast<double>(rows - 1), std::max(1.0, target_spacing))
                 : 0.0;
    const double jitter_x = 0.5 * (spacing_x - 1.0) * (1.0 - 1e-9);
    const double jitter_z = rows > 1 ? 0.5 * (spacing_z - 1.0) * (1.0 - 1e-9) : 0.0;
    const std::uint64_t sites = columns * rows;

    const RandomStream random(scene.seed, scene.realization);
    // Partial Fisher-Yates shuffle of the site indices.
    std::vector<std::uint64_t> site(sites);
    std::iota(site.begin(), site.end(), 0);
    for (std::uint64_t k = 0; k < n; ++k) {
        const RandomBits bits = random.bits(Stream::initial_positions, k, 0);
        const std::uint64_t pick =
            k + static_cast<std::uint64_t>(uniform_closed_open(bits.word[0]) *
                                           static_cast<double>(sites - k));
        std::swap(site[k], site[std::min(pick, sites - 1)]);
    }

    DiskArrays disks;
    disks.x.resize(n);
    disks.z.resize(n);
    disks.vx.resize(n);
    disks.vz.resize(n);
    const double thermal_speed = std::sqrt(scene.wall_temperature); // (kT0/m)^(1/2), m = 1
    for (std::uint64_t k = 0; k < n; ++k) {
        const RandomBits bits = random.bits(Stream::initial_positions, k, 0);
        const std::uint64_t column = site[k] % columns, row = site[k] / columns;
        const double z_site = bottom + static_cast<double>(row) * spacing_z;
        const double x_site = (static_cast<double>(column) + 0.5) * spacing_x;
        disks.x[k] = x_site + jitter_x * (2.0 * uniform_closed_open(bits.word[1]) - 1.0);
        // Clamping into the band only moves a disk towards its own site: still no overlap.
        disks.z[k] = std::clamp(z_site + jitter_z * (2.0 * uniform_closed_open(bits.word[2]) - 1.0),
                                bottom, top);
        if (disks.x[k] >= scene.width) disks.x[k] -= scene.width;
        if (disks.x[k] < 0.0) disks.x[k] += scene.width;
        const RandomBits v = random.bits(Stream::initial_velocities, k, 0);
        disks.vz[k] = thermal_speed * standard_normal(v.word[0], v.word[1]);
        // Velocities in x come in opposite pairs, so the total x-momentum is exactly zero;
        // the bottom wall never changes v_x, so it stays zero.
        if (k % 2 == 0)
            disks.vx[k] = k + 1 < n ? thermal_speed * standard_normal(v.word[2], v.word[3]) : 0.0;
        else
            disks.vx[k] = -disks.vx[k - 1];
    }
    return disks;
}

} // namespace gfdr
