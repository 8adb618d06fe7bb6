// One realization of a campaign on disk: what the reductions need (samples, profile, snapshot,
// event counts), in a small binary file with a format version and a checksum. Files are written
// to a temporary name and renamed, so a killed campaign leaves whole files or none.
#pragma once

#include "measure/ensemble.hpp"

#include <optional>
#include <string>

namespace gfdr::reproduce {

inline constexpr std::uint32_t realization_format_version = 1;

void write_realization(const std::string& path, const verify::Realization& realization);
// nullopt if the file is missing; throws ConfigError if it is truncated, corrupt or foreign.
std::optional<verify::Realization> read_realization(const std::string& path);

} // namespace gfdr::reproduce
