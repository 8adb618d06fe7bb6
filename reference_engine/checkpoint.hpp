// Checkpoints: the raw engine state (local clocks, counters, pending events, random draw
// counts), the scene that produced it and the next sample index, with a format version and a
// checksum. Restoring does not re-predict anything, so the run continues bit-identically.
#pragma once

#include "engine.hpp"
#include "observers.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace gfdr {

// The format history is in docs/CHANGELOG.md.
inline constexpr std::uint32_t checkpoint_format_version = 5;
inline constexpr std::uint32_t oldest_readable_checkpoint_version = 3;

struct Checkpoint {
    std::string scene_toml;
    std::uint64_t next_sample = 0;
    EngineState state;
    // A checkpoint written during a run (simulate --checkpoint-every) also carries what the
    // observers hold, so that --resume reproduces the uninterrupted run's outputs exactly.
    bool in_progress = false;
    double run_start = 0.0;
    std::vector<SystemSample> samples;
    ProfileAccumulator::Sums profile;
    // The engine's totals at the run's start, so that a resumed run reports the same totals of
    // its own as an uninterrupted one (in-progress checkpoints of format 5 and later).
    std::optional<EngineTotals> run_start_totals;
};

std::string serialize_checkpoint(const Checkpoint& checkpoint);
// FNV-1a, 64 bit: the checksum stored after the body (enough to catch truncation and
// corruption, not an adversary). Public so that tools and fuzzers can reseal edited files.
std::uint64_t checkpoint_checksum(const char* data, std::size_t size);
// Throws ConfigError (naming `source`) on a wrong magic, version, size or checksum.
Checkpoint deserialize_checkpoint(const std::string& bytes, const std::string& source);
Checkpoint read_checkpoint(const std::string& path);

} // namespace gfdr
