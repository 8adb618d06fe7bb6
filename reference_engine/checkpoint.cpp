#include "checkpoint.hpp"

#include "errors.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

namespace gfdr {
namespace {

constexpr char magic[8] = {'G', 'F', 'D', 'R', 'C', 'K', 'P', 'T'};

std::uint64_t checksum(const char* data, std::size_t size) {
    return checkpoint_checksum(data, size);
}

class ByteWriter {
  public:
    template <class T>
    void put(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
    }
    template <class T>
    void put_vector(const std::vector<T>& values) {
        put<std::uint64_t>(values.size());
        if (!values.empty())
            bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
    }
    void put_string(const std::string& text) {
        put<std::uint64_t>(text.size());
        bytes_.append(text);
    }
    std::string& bytes() { return bytes_; }

  private:
    std::string bytes_;
};

class ByteReader {
  public:
    ByteReader(const std::string& bytes, std::size_t end, std::string source)
        : bytes_(bytes), end_(end), source_(std::move(source)) {}
    template <class T>
    T get() {
        T value;
        need(sizeof(T));
        std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
        offset_ += sizeof(T);
        return value;
    }
    template <class T>
    std::vector<T> get_vector(std::uint64_t expected_size) {
        const auto size = get<std::uint64_t>();
        if (size != expected_size) corrupt("array of " + std::to_string(size) + " entries");
        if (size > (end_ - offset_) / sizeof(T))
            corrupt("truncated"); // no overflow of size * sizeof(T)
        std::vector<T> values(size);
        if (size > 0) std::memcpy(values.data(), bytes_.data() + offset_, size * sizeof(T));
        offset_ += size * sizeof(T);
        return values;
    }
    std::uint64_t peek_size() const {
        std::uint64_t size;
        need(sizeof(size));
        std::memcpy(&size, bytes_.data() + offset_, sizeof(size));
        if (size > (end_ - offset_) / sizeof(double)) corrupt("array size");
        return size;
    }
    std::string get_string() {
        const auto size = get<std::uint64_t>();
        need(size);
        std::string text = bytes_.substr(offset_, size);
        offset_ += size;
        return text;
    }
    [[noreturn]] void corrupt(const std::string& what) const {
        throw ConfigError(source_ + ": corrupt checkpoint (" + what + ")");
    }

  private:
    void need(std::uint64_t size) const {
        if (size > end_ - offset_) corrupt("truncated");
    }
    const std::string& bytes_;
    std::size_t offset_ = sizeof(magic) + sizeof(std::uint32_t), end_;
    std::string source_;
};

} // namespace

std::uint64_t checkpoint_checksum(const char* data, std::size_t size) {
    std::uint64_t hash = 0xcbf29ce484222325ull;
    for (std::size_t k = 0; k < size; ++k) {
        hash ^= static_cast<unsigned char>(data[k]);
        hash *= 0x100000001b3ull;
    }
    return hash;
}

std::string serialize_checkpoint(const Checkpoint& checkpoint) {
    const EngineState& s = checkpoint.state;
    ByteWriter out;
    out.bytes().append(magic, sizeof(magic));
    out.put(checkpoint_format_version);
    out.put_string(checkpoint.scene_toml);
    out.put(checkpoint.next_sample);
    out.put<std::uint64_t>(s.x.size());
    for (const auto* array : {&s.x, &s.z, &s.vx, &s.vz, &s.local_time, &s.last_collision})
        out.put_vector(*array);
    for (const auto* array : {&s.counter, &s.wall_draws, &s.rapid_collisions})
        out.put_vector(*array);
    out.put_vector(s.cell);
    // Field by field: the struct's padding bytes are indeterminate.
    for (const auto* events : {&s.event, &s.candidate, &s.runner_up})
        for (const Event& e : *events) {
            out.put(e.time);
            out.put(e.partner_counter);
            out.put(e.partner);
            out.put(static_cast<std::uint8_t>(e.kind));
        }
    out.put(s.now);
    out.put(s.time_offset);
    out.put(s.gravity);
    out.put(s.last_event_time);
    out.put<std::uint8_t>(s.gravity_step_done ? 1 : 0);
    out.put(s.same_time_events);
    // Written as raw bytes: a new field changes the format (a new version, CHANGELOG.md).
    static_assert(sizeof(EventCounts) == 8 * sizeof(std::uint64_t) &&
                  sizeof(Bookkeeping) == 5 * sizeof(double));
    out.put(s.counts);
    out.put(s.books);
    out.put<std::uint8_t>(checkpoint.in_progress ? 1 : 0);
    out.put(checkpoint.run_start);
    out.put<std::uint64_t>(checkpoint.samples.size());
    for (const SystemSample& sample : checkpoint.samples)
        for (const double v : {sample.time, sample.Z, sample.Vz, sample.K, sample.Kx, sample.Kz})
            out.put(v);
    out.put(checkpoint.profile.samples);
    for (const auto* sums :
         {&checkpoint.profile.count, &checkpoint.profile.vx2, &checkpoint.profile.vz2})
        out.put_vector(*sums);
    const EngineTotals start = checkpoint.run_start_totals.value_or(EngineTotals{});
    out.put<std::uint8_t>(checkpoint.run_start_totals ? 1 : 0);
    out.put(start.counts);
    out.put(start.books);
    out.put(start.gravity_impulse);
    out.put(checksum(out.bytes().data(), out.bytes().size()));
    return std::move(out.bytes());
}

namespace {

// The format version, after checking the magic, the version's range and the checksum; `body`:
// the size without the checksum.
std::uint32_t checked_version(const std::string& bytes, const std::string& source,
                              std::size_t& body) {
    const std::size_t header = sizeof(magic) + sizeof(std::uint32_t);
    if (bytes.size() < header + sizeof(std::uint64_t) ||
        std::memcmp(bytes.data(), magic, sizeof(magic)) != 0)
        throw ConfigError(source + ": not a granular-fdr checkpoint (bad magic or too short)");
    std::uint32_t version;
    std::memcpy(&version, bytes.data() + sizeof(magic), sizeof(version));
    if (version < oldest_readable_checkpoint_version || version > checkpoint_format_version)
        throw ConfigError(source + ": checkpoint format version " + std::to_string(version) +
                          ": valid range [" + std::to_string(oldest_readable_checkpoint_version) +
                          ", " + std::to_string(checkpoint_format_version) + "]");
    body = bytes.size() - sizeof(std::uint64_t);
    std::uint64_t stored;
    std::memcpy(&stored, bytes.data() + body, sizeof(stored));
    if (stored != checksum(bytes.data(), body))
        throw ConfigError(source +
                          ": corrupt checkpoint (checksum mismatch: truncated or damaged)");

    return version;
}

void read_events(ByteReader& in, EngineState& s, std::uint64_t n, std::uint32_t version) {
    std::vector<std::vector<Event>*> event_arrays{&s.event, &s.candidate};
    if (version >= 4) event_arrays.push_back(&s.runner_up);
    for (auto* events : event_arrays) {
        events->resize(n);
        for (Event& e : *events) {
            e.time = in.get<double>();
            e.partner_counter = in.get<std::uint64_t>();
            e.partner = in.get<std::uint32_t>();
            const auto kind = in.get<std::uint8_t>();
            if (kind > static_cast<std::uint8_t>(EventKind::horizon) || e.partner >= n)
                in.corrupt("event record");
            e.kind = static_cast<EventKind>(kind);
        }
    }
}

void read_engine_state(ByteReader& in, EngineState& s, std::uint64_t n, std::uint32_t version) {
    for (auto* array : {&s.x, &s.z, &s.vx, &s.vz, &s.local_time, &s.last_collision})
        *array = in.get_vector<double>(n);
    for (auto* array : {&s.counter, &s.wall_draws, &s.rapid_collisions})
        *array = in.get_vector<std::uint64_t>(n);
    s.cell = in.get_vector<std::uint32_t>(n);
    read_events(in, s, n, version);
    if (version < 4) { // no runner-up: the candidate's time bounds every other pair
        s.runner_up.resize(n);
        for (std::uint32_t i = 0; i < n; ++i)
            s.runner_up[i] = {s.candidate[i].time, 0, i, EventKind::none};
    }
    for (const std::uint32_t c : s.cell)
        if (c == 0xffffffffu) in.corrupt("cell index");
    s.now = in.get<double>();
    s.time_offset = in.get<double>();
    s.gravity = in.get<double>();
    s.last_event_time = in.get<double>();
    s.gravity_step_done = in.get<std::uint8_t>() != 0;
    s.same_time_events = in.get<std::uint64_t>();
    s.counts = in.get<EventCounts>();
    s.books = in.get<Bookkeeping>();
}

void read_run(ByteReader& in, Checkpoint& checkpoint, std::size_t body, std::uint32_t version) {
    checkpoint.in_progress = in.get<std::uint8_t>() != 0;
    checkpoint.run_start = in.get<double>();
    const auto samples = in.get<std::uint64_t>();
    if (samples > body / (6 * sizeof(double))) in.corrupt("sample count");
    checkpoint.samples.resize(samples);
    for (SystemSample& sample : checkpoint.samples)
        for (double* v : {&sample.time, &sample.Z, &sample.Vz, &sample.K, &sample.Kx, &sample.Kz})
            *v = in.get<double>();
    checkpoint.profile.samples = in.get<std::uint64_t>();
    for (auto* sums : {&checkpoint.profile.count, &checkpoint.profile.vx2, &checkpoint.profile.vz2})
        *sums = in.get_vector<double>(in.peek_size());
    if (version >= 5) {
        const bool known = in.get<std::uint8_t>() != 0;
        EngineTotals start;
        start.counts = in.get<EventCounts>();
        start.books = in.get<Bookkeeping>();
        start.gravity_impulse = in.get<double>();
        if (known) checkpoint.run_start_totals = start;
    }
}

} // namespace

Checkpoint deserialize_checkpoint(const std::string& bytes, const std::string& source) {
    std::size_t body = 0;
    const std::uint32_t version = checked_version(bytes, source, body);
    ByteReader in(bytes, body, source);
    Checkpoint checkpoint;
    checkpoint.scene_toml = in.get_string();
    checkpoint.next_sample = in.get<std::uint64_t>();
    const auto n = in.get<std::uint64_t>();
    if (n == 0 || n > 10'000'000) in.corrupt("disk count " + std::to_string(n));
    read_engine_state(in, checkpoint.state, n, version);
    read_run(in, checkpoint, body, version);
    return checkpoint;
}

Checkpoint read_checkpoint(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(path + ": cannot read the checkpoint");
    std::ostringstream bytes;
    bytes << in.rdbuf();
    return deserialize_checkpoint(bytes.str(), path);
}

} // namespace gfdr
