// Event-time and collision kernels: pure functions of plain values, each with its equation.
// Every time returned is >= 0 (never before now) or +infinity (no event). Roots are taken with
// the cancellation-free form of the quadratic formula.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace gfdr {

inline constexpr double never = std::numeric_limits<double>::infinity();

// Time until two disks touch (|dr + dv t| = sigma), dr = r_j - r_i and dv = v_j - v_i at a
// common time. Gravity acts equally on both disks, so their relative motion is ballistic and
// the contact condition is the quadratic dv^2 t^2 + 2 b t + (dr^2 - sigma^2) = 0, b = dr.dv.
// Overlapping and approaching: collide now. Overlapping and receding: no event.
inline double pair_contact_time(double dx, double dz, double dvx, double dvz, double sigma) {
    const double b = dx * dvx + dz * dvz;
    if (b >= 0.0) return never; // receding or sliding tangentially
    const double gap = dx * dx + dz * dz - sigma * sigma;
    if (gap <= 0.0) return 0.0; // overlapped by roundoff and approaching
    // b^2 - dv^2 gap rewritten with Lagrange's identity as dv^2 sigma^2 - (dr x dv)^2: for a
    // distant head-on approach b^2 and dv^2 gap are huge and nearly equal, while this form
    // has no cancellation at all. Near-tangent contacts stay ill-conditioned in any form.
    const double dv2 = dvx * dvx + dvz * dvz;
    const double cross = dx * dvz - dz * dvx;
    const double discriminant = dv2 * sigma * sigma - cross * cross;
    if (discriminant <= 0.0) return never; // miss (or grazing without interpenetration)
    // Smaller root gap/(-b + sqrt(disc)): no subtraction of nearly equal numbers since b < 0.
    return gap / (-b + std::sqrt(discriminant));
}

// Time until a height falls by `drop` >= 0 under gravity g: solves drop + vz t - g t^2/2 = 0
// for the positive root, i.e. when z(t) = z0 - drop for a disk at z0 with upward velocity vz.
// Used for the bottom wall (drop = z - sigma/2) and for a cell's lower edge.
inline double fall_time(double drop, double vz, double gravity) {
    if (drop < 0.0) drop = 0.0; // roundoff put it just below the target: it is there now
    if (gravity == 0.0) return vz < 0.0 ? drop / -vz : never;
    const double root = std::sqrt(vz * vz + 2.0 * gravity * drop);
    // vz >= 0: (vz + root)/g adds positives. vz < 0: the same root written 2 drop/(root - vz).
    return vz >= 0.0 ? (vz + root) / gravity : 2.0 * drop / (root - vz);
}

// Time until a disk rising with vz reaches a height `rise` >= 0 above it under gravity g:
// the first positive root of rise - vz t + g t^2/2 = 0, or never if the parabola turns first.
// Used for the top wall (rise = H - sigma/2 - z) and for a cell's upper edge.
inline double rise_time(double rise, double vz, double gravity) {
    if (vz <= 0.0) return never;
    if (rise < 0.0) rise = 0.0;
    // g = 0: the root below with sqrt(vz^2) = vz exactly, without the square root.
    if (gravity == 0.0) return rise / vz;
    const double discriminant = vz * vz - 2.0 * gravity * rise;
    if (discriminant < 0.0) return never; // turning point below the target
    // Smaller root (vz - sqrt(disc))/g written as 2 rise/(vz + sqrt(disc)): no cancellation.
    return 2.0 * rise / (vz + std::sqrt(discriminant));
}

// Time until a coordinate moving at constant velocity v leaves [low, high).
inline double linear_exit_time(double position, double v, double low, double high) {
    // std::max, not std::fmax: the same for numbers, and inlined (fmax is a libm call).
    if (v > 0.0) return std::max(0.0, (high - position) / v);
    if (v < 0.0) return std::max(0.0, (low - position) / v);
    return never;
}

// Time until a point at offset (ox, oz) from a circle's centre, inside it, moving at (vx, vz)
// leaves the circle of radius rho: the positive root of v^2 t^2 + 2 b t + (o^2 - rho^2) = 0,
// b = o.v. The constant term is <= 0, so the roots have opposite signs; the positive one in the
// form without cancellation for either sign of b. Already outside (roundoff): leave now.
inline double circle_exit_time(double ox, double oz, double vx, double vz, double rho) {
    const double a = vx * vx + vz * vz;
    if (a == 0.0) return never;
    const double c = ox * ox + oz * oz - rho * rho;
    if (c >= 0.0) return 0.0;
    const double b = ox * vx + oz * vz;
    const double root = std::sqrt(b * b - a * c);
    return b > 0.0 ? -c / (b + root) : (root - b) / a;
}

// Velocity change of disk i in a collision of smooth equal-mass disks with normal restitution
// r: dv_i = (1+r)/2 (dv.n) n with n = dr/|dr| pointing from i to j; disk j gets -dv_i.
// Tangential velocities are unchanged, momentum is conserved, and the kinetic energy lost is
// (1-r^2)/4 m (dv.n)^2. Returns zeros (no change) if the disks are not approaching.
struct ImpulseResult {
    double dvx_i, dvz_i, normal_speed;
};
inline ImpulseResult collision_impulse(double dx, double dz, double dvx, double dvz,
                                       double restitution) {
    const double distance = std::sqrt(dx * dx + dz * dz);
    const double nx = dx / distance, nz = dz / distance;
    const double normal_speed = dvx * nx + dvz * nz; // < 0 when approaching
    if (!(normal_speed < 0.0)) return {0.0, 0.0, 0.0};
    const double factor = 0.5 * (1.0 + restitution) * normal_speed;
    return {factor * nx, factor * nz, normal_speed};
}

// Position and velocity of a disk a time dt after its local time, on its parabola.
inline double height_after(double z, double vz, double gravity, double dt) {
    return z + dt * (vz - 0.5 * gravity * dt);
}
inline double vertical_velocity_after(double vz, double gravity, double dt) {
    return vz - gravity * dt;
}

} // namespace gfdr
