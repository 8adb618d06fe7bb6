#include "realization_kind.hpp"

#include "reference_engine/errors.hpp"

#include <array>
#include <utility>

namespace gfdr::reproduce {
namespace {

constexpr std::array<std::pair<RealizationKind, const char*>, 8> names{{
    {RealizationKind::rung, "rung"},
    {RealizationKind::stationary, "stationary"},
    {RealizationKind::plus, "plus"},
    {RealizationKind::minus, "minus"},
    {RealizationKind::small_plus, "small_plus"},
    {RealizationKind::small_minus, "small_minus"},
    {RealizationKind::large_plus, "large_plus"},
    {RealizationKind::large_minus, "large_minus"},
}};

} // namespace

std::string to_string(RealizationKind kind) {
    for (const auto& [k, name] : names)
        if (k == kind) return name;
    return "?";
}

RealizationKind realization_kind(const std::string& name) {
    for (const auto& [kind, n] : names)
        if (name == n) return kind;
    throw ConfigError("'" + name + "': not a realization kind");
}

RealizationKind step_kind(StepSize size, bool plus) {
    switch (size) {
    case StepSize::small:
        return plus ? RealizationKind::small_plus : RealizationKind::small_minus;
    case StepSize::large:
        return plus ? RealizationKind::large_plus : RealizationKind::large_minus;
    case StepSize::main:
        break;
    }
    return plus ? RealizationKind::plus : RealizationKind::minus;
}

std::optional<StepSize> step_size(RealizationKind kind) {
    switch (kind) {
    case RealizationKind::plus:
    case RealizationKind::minus:
        return StepSize::main;
    case RealizationKind::small_plus:
    case RealizationKind::small_minus:
        return StepSize::small;
    case RealizationKind::large_plus:
    case RealizationKind::large_minus:
        return StepSize::large;
    case RealizationKind::rung:
    case RealizationKind::stationary:
        break;
    }
    return std::nullopt;
}

bool is_plus(RealizationKind kind) {
    return kind == RealizationKind::plus || kind == RealizationKind::small_plus ||
           kind == RealizationKind::large_plus;
}

} // namespace gfdr::reproduce
