// libFuzzer target for the checkpoint reader: deserialize_checkpoint may only ever
// throw ConfigError, and a checkpoint it accepts must survive serialize -> deserialize with every
// array and field bit-identical. Any other exception escapes; a broken round trip aborts.
// Fields are compared one by one where that names the culprit, and the two serialisations are
// compared byte for byte, which also covers fields added to Checkpoint after this was written.
//
// Random bytes almost never carry the right checksum, so each input is tried twice: as given
// (the magic, version and checksum checks), and with the magic and version put in place and
// the checksum recomputed (the body parser: sizes, counts, event records, cell indices).
// Seeds: corpus/checkpoint/ (small checkpoints written by `simulate`).
#include "reference_engine/checkpoint.hpp"
#include "reference_engine/errors.hpp"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace {

constexpr char magic[8] = {'G', 'F', 'D', 'R', 'C', 'K', 'P', 'T'};
constexpr std::size_t header_size = sizeof(magic) + sizeof(std::uint32_t);

// The checksum over everything before the trailing one (checkpoint.cpp's own function).
std::uint64_t fnv1a(const char* data, std::size_t size) {
    return gfdr::checkpoint_checksum(data, size);
}

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "checkpoint_fuzz: round trip broken: %s\n", what);
    std::abort();
}

// Bit for bit: NaN equals itself, and -0 differs from +0.
bool same_bits(double a, double b) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool same_bits(std::uint64_t a, std::uint64_t b) {
    return a == b;
}
bool same_bits(std::uint32_t a, std::uint32_t b) {
    return a == b;
}

template <class T>
bool same_array(const std::vector<T>& a, const std::vector<T>& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                      [](T x, T y) { return same_bits(x, y); });
}

bool same_sample(const gfdr::SystemSample& a, const gfdr::SystemSample& b) {
    return same_bits(a.time, b.time) && same_bits(a.Z, b.Z) && same_bits(a.Vz, b.Vz) &&
           same_bits(a.K, b.K) && same_bits(a.Kx, b.Kx) && same_bits(a.Kz, b.Kz);
}

bool same_books(const gfdr::Bookkeeping& a, const gfdr::Bookkeeping& b) {
    return same_bits(a.bottom_wall_momentum, b.bottom_wall_momentum) &&
           same_bits(a.bottom_wall_energy, b.bottom_wall_energy) &&
           same_bits(a.top_wall_momentum, b.top_wall_momentum) &&
           same_bits(a.dissipated_energy, b.dissipated_energy) &&
           same_bits(a.gravity_impulse_offset, b.gravity_impulse_offset);
}

// EventCounts is all uint64_t (no padding), so its bytes are its value.
static_assert(std::has_unique_object_representations_v<gfdr::EventCounts>);
bool same_counts(const gfdr::EventCounts& a, const gfdr::EventCounts& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// Event has padding: compare field by field.
bool same_events(const std::vector<gfdr::Event>& a, const std::vector<gfdr::Event>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (!same_bits(a[k].time, b[k].time) || a[k].partner_counter != b[k].partner_counter ||
            a[k].partner != b[k].partner || a[k].kind != b[k].kind)
            return false;
    return true;
}

void check_round_trip(const gfdr::Checkpoint& first) {
    const std::string bytes = gfdr::serialize_checkpoint(first);
    gfdr::Checkpoint second;
    try {
        second = gfdr::deserialize_checkpoint(bytes, "round-trip.bin");
    } catch (const gfdr::ConfigError& error) {
        std::fprintf(stderr, "%s\n", error.what());
        fail("serialize_checkpoint wrote bytes that deserialize_checkpoint rejects");
    }
    const gfdr::EngineState &a = first.state, &b = second.state;
    if (first.scene_toml != second.scene_toml) fail("scene_toml");
    if (first.next_sample != second.next_sample) fail("next_sample");
    if (!same_array(a.x, b.x) || !same_array(a.z, b.z) || !same_array(a.vx, b.vx) ||
        !same_array(a.vz, b.vz) || !same_array(a.local_time, b.local_time) ||
        !same_array(a.last_collision, b.last_collision))
        fail("a double array");
    if (!same_array(a.counter, b.counter) || !same_array(a.wall_draws, b.wall_draws) ||
        !same_array(a.rapid_collisions, b.rapid_collisions) || !same_array(a.cell, b.cell))
        fail("an integer array");
    if (!same_events(a.event, b.event) || !same_events(a.candidate, b.candidate) ||
        !same_events(a.runner_up, b.runner_up))
        fail("an event array");
    if (!same_bits(a.now, b.now) || !same_bits(a.time_offset, b.time_offset) ||
        !same_bits(a.gravity, b.gravity) || !same_bits(a.last_event_time, b.last_event_time) ||
        a.gravity_step_done != b.gravity_step_done || a.same_time_events != b.same_time_events)
        fail("a clock field");
    if (!same_counts(a.counts, b.counts) || !same_books(a.books, b.books))
        fail("the event counts or the bookkeeping");
    if (first.in_progress != second.in_progress || !same_bits(first.run_start, second.run_start))
        fail("in_progress or run_start");
    if (first.samples.size() != second.samples.size()) fail("the number of samples");
    for (std::size_t k = 0; k < first.samples.size(); ++k)
        if (!same_sample(first.samples[k], second.samples[k])) fail("a sample");
    if (first.profile.samples != second.profile.samples ||
        !same_array(first.profile.count, second.profile.count) ||
        !same_array(first.profile.vx2, second.profile.vx2) ||
        !same_array(first.profile.vz2, second.profile.vz2))
        fail("the profile sums");
    if (gfdr::serialize_checkpoint(second) != bytes) fail("the serialised bytes differ");
}

void try_bytes(const std::string& bytes) {
    gfdr::Checkpoint checkpoint;
    try {
        checkpoint = gfdr::deserialize_checkpoint(bytes, "fuzz.bin");
    } catch (const gfdr::ConfigError&) {
        return;
    }
    check_round_trip(checkpoint);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    try_bytes(bytes);

    if (bytes.size() >= header_size + sizeof(std::uint64_t)) {
        std::memcpy(bytes.data(), magic, sizeof(magic));
        std::memcpy(bytes.data() + sizeof(magic), &gfdr::checkpoint_format_version,
                    sizeof(gfdr::checkpoint_format_version));
        const std::size_t body = bytes.size() - sizeof(std::uint64_t);
        const std::uint64_t sum = fnv1a(bytes.data(), body);
        std::memcpy(bytes.data() + body, &sum, sizeof(sum));
        try_bytes(bytes);
    }
    return 0;
}
