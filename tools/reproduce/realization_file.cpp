#include "realization_file.hpp"

#include "reference_engine/atomic_file.hpp"
#include "reference_engine/checkpoint.hpp"
#include "reference_engine/errors.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

namespace gfdr::reproduce {
namespace {

constexpr char magic[8] = {'G', 'F', 'D', 'R', 'R', 'E', 'A', 'L'};

class Writer {
  public:
    template <class T>
    void value(const T& v) {
        bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    template <class T>
    void vector(const std::vector<T>& v) {
        value<std::uint64_t>(v.size());
        if (!v.empty())
            bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    std::string& bytes() { return bytes_; }

  private:
    std::string bytes_;
};

class Reader {
  public:
    Reader(const std::string& bytes, std::string source)
        : bytes_(bytes), source_(std::move(source)) {}
    template <class T>
    T value() {
        T v;
        need(sizeof v);
        std::memcpy(&v, bytes_.data() + at_, sizeof v);
        at_ += sizeof v;
        return v;
    }
    template <class T>
    std::vector<T> vector() {
        const auto n = value<std::uint64_t>();
        if (n > (bytes_.size() - at_) / sizeof(T)) fail("a length beyond the end of the file");
        std::vector<T> v(n);
        if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
        at_ += n * sizeof(T);
        return v;
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw ConfigError(source_ + ": not a readable realization file (" + what + ")");
    }

  private:
    void need(std::size_t n) const {
        if (bytes_.size() - at_ < n) fail("truncated");
    }
    const std::string& bytes_;
    std::string source_;
    std::size_t at_ = 0;
};

} // namespace

void write_realization(const std::string& path, const verify::Realization& r) {
    Writer w;
    w.bytes().append(magic, sizeof magic);
    w.value(realization_format_version);
    w.vector(r.samples);
    w.vector(r.profile);
    w.vector(r.snapshot_x);
    w.vector(r.snapshot_z);
    w.value(r.counts_start);
    w.value(r.counts_end);
    w.value(r.record_start);
    w.value(r.record_end);
    const std::uint64_t checksum = checkpoint_checksum(w.bytes().data(), w.bytes().size());
    w.value(checksum);
    write_file_atomically(path, w.bytes());
}

std::optional<verify::Realization> read_realization(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream buffer;
    buffer << in.rdbuf();
    const std::string bytes = buffer.str();
    Reader check(bytes, path);
    if (bytes.size() < sizeof magic + sizeof(std::uint32_t) + sizeof(std::uint64_t) ||
        std::memcmp(bytes.data(), magic, sizeof magic) != 0)
        check.fail("wrong magic or too short");
    std::uint64_t stored;
    std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
    if (stored != checkpoint_checksum(bytes.data(), bytes.size() - sizeof stored))
        check.fail("checksum mismatch");
    const std::string body =
        bytes.substr(sizeof magic, bytes.size() - sizeof magic - sizeof stored);
    Reader read(body, path);
    if (read.value<std::uint32_t>() != realization_format_version)
        read.fail("another format version");
    verify::Realization r;
    r.samples = read.vector<SystemSample>();
    r.profile = read.vector<ProfileRow>();
    r.snapshot_x = read.vector<double>();
    r.snapshot_z = read.vector<double>();
    r.counts_start = read.value<EventCounts>();
    r.counts_end = read.value<EventCounts>();
    r.record_start = read.value<double>();
    r.record_end = read.value<double>();
    return r;
}

} // namespace gfdr::reproduce
