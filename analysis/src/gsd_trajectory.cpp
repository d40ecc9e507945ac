// GSD (file layer 2.0) in HOOMD-blue's `hoomd` schema 1.4, as gsd.hoomd and OVITO read it. The
// layout: the 256-byte header, a fixed name list (every chunk name this writer uses, so a chunk's
// id is its place in kNames), the data chunks of each frame, and an index block of 32-byte
// entries sorted by frame, then id. A frame's entries are written, in one write, after its data:
// a run killed mid-frame leaves the frames before it whole. When the index block fills, a block
// twice its size is written at the end of the file and the header pointed at it.
//
// HOOMD's box is centred on the origin, so positions are written less half the box (x, y, z of
// our box start at 0); HOOMD's particle fields are float32, and the fields HOOMD lacks are
// `log/` chunks at full precision: time, the ids, top and bottom charge, contact counts.
#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "trajectory_formats.hpp"

namespace grainstorm::analysis {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kMagic = 0x65DF65DF65DF65DFull;
constexpr std::uint32_t version(std::uint32_t major, std::uint32_t minor) {
  return major << 16 | minor;
}
constexpr const char* kApplication = "grainstorm";

enum Name : std::uint16_t {
  kStep,
  kDimensions,
  kBox,
  kN,
  kTypes,
  kPosition,
  kVelocity,
  kDiameter,
  kCharge,
  kTime,
  kId,
  kTop,
  kBottom,
  kContacts,
  kNameCount
};
constexpr std::array<const char*, kNameCount> kNames{
    "configuration/step",   "configuration/dimensions",
    "configuration/box",    "particles/N",
    "particles/types",      "particles/position",
    "particles/velocity",   "particles/diameter",
    "particles/charge",     "log/time",
    "log/particles/id",     "log/particles/top",
    "log/particles/bottom", "log/particles/contacts"};

enum Type : std::uint8_t {
  kUint8 = 1,
  kUint32 = 3,
  kUint64 = 4,
  kInt8 = 5,
  kInt32 = 7,
  kFloat = 9,
  kDouble = 10
};

struct Header {
  std::uint64_t magic = kMagic;
  std::uint64_t index_location = 0;
  std::uint64_t index_allocated_entries = 0;
  std::uint64_t namelist_location = 0;
  std::uint64_t namelist_allocated_entries = 0;  // in 64-byte units
  std::uint32_t schema_version = version(1, 4);
  std::uint32_t gsd_version = version(2, 0);
  char application[64]{};
  char schema[64]{};
  char reserved[80]{};
};
static_assert(sizeof(Header) == 256);

struct IndexEntry {
  std::uint64_t frame = 0;
  std::uint64_t N = 0;
  std::int64_t location = 0;
  std::uint32_t M = 0;
  std::uint16_t id = 0;
  std::uint8_t type = 0;
  std::uint8_t flags = 0;
};
static_assert(sizeof(IndexEntry) == 32);

constexpr std::uint64_t kNamelistBytes = 1024;
constexpr std::uint64_t kInitialIndexEntries = 256;

// A chunk of one frame: its entry (location filled in when written) and its bytes.
struct Chunk {
  IndexEntry entry;
  std::vector<char> bytes;
};

template <class T>
Chunk chunk(Name name, Type type, std::uint64_t n, std::uint32_t m, const std::vector<T>& values) {
  Chunk c;
  c.entry.N = n;
  c.entry.M = m;
  c.entry.id = name;
  c.entry.type = type;
  c.bytes.resize(values.size() * sizeof(T));
  std::memcpy(c.bytes.data(), values.data(), c.bytes.size());
  return c;
}

class GsdTrajectory final : public TrajectoryFile {
 public:
  GsdTrajectory(const fs::path& path, std::optional<std::int64_t> through_step) : path_(path) {
    if (through_step && fs::exists(path)) {
      fd_ = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
      if (fd_ < 0) fail("open");
      reopen(*through_step);
    } else {
      fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd_ < 0) fail("create");
      create();
    }
  }
  ~GsdTrajectory() override { ::close(fd_); }
  GsdTrajectory(const GsdTrajectory&) = delete;
  GsdTrajectory& operator=(const GsdTrajectory&) = delete;

  void append(const TrajectoryFrame& f) override {
    std::vector<Chunk> chunks = frame_chunks(f);
    const std::uint64_t frame = frames_;
    std::vector<IndexEntry> entries;
    for (Chunk& c : chunks) {
      c.entry.frame = frame;
      c.entry.location = static_cast<std::int64_t>(end_);
      write_at(c.bytes.data(), c.bytes.size(), end_);
      end_ += c.bytes.size();
      entries.push_back(c.entry);
    }
    if (index_.size() + entries.size() > header_.index_allocated_entries)
      grow_index(entries.size());
    write_at(entries.data(), entries.size() * sizeof(IndexEntry),
             header_.index_location + index_.size() * sizeof(IndexEntry));
    index_.insert(index_.end(), entries.begin(), entries.end());
    ++frames_;
    last_ = f.step;
  }

  std::optional<std::int64_t> last_step() const override { return last_; }

  void sync() override {
    if (::fdatasync(fd_) != 0) fail("fdatasync");
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw std::system_error(errno, std::generic_category(),
                            std::string(what) + " the trajectory " + path_.string());
  }
  [[noreturn]] void foreign(const std::string& why) const {
    throw std::runtime_error(path_.string() +
                             " is not a GSD trajectory this program wrote: " + why);
  }

  void write_at(const void* data, std::size_t size, std::uint64_t at) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
      const ssize_t n = ::pwrite(fd_, p, size, static_cast<off_t>(at));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail("write");
      p += n;
      at += static_cast<std::uint64_t>(n);
      size -= static_cast<std::size_t>(n);
    }
  }
  void read_at(void* data, std::size_t size, std::uint64_t at) const {
    const ssize_t n = ::pread(fd_, data, size, static_cast<off_t>(at));
    if (n < 0) fail("read");
    if (static_cast<std::size_t>(n) != size) foreign("it ends early");
  }

  void create() {
    std::strncpy(header_.application, kApplication, sizeof header_.application - 1);
    std::strncpy(header_.schema, "hoomd", sizeof header_.schema - 1);
    header_.namelist_location = sizeof(Header);
    header_.namelist_allocated_entries = kNamelistBytes / 64;
    header_.index_location = header_.namelist_location + kNamelistBytes;
    header_.index_allocated_entries = kInitialIndexEntries;
    std::vector<char> names(kNamelistBytes, 0);
    std::size_t at = 0;
    for (const char* name : kNames) {
      std::memcpy(names.data() + at, name, std::strlen(name) + 1);
      at += std::strlen(name) + 1;
    }
    write_at(&header_, sizeof header_, 0);
    write_at(names.data(), names.size(), header_.namelist_location);
    const std::vector<IndexEntry> empty(kInitialIndexEntries);
    write_at(empty.data(), empty.size() * sizeof(IndexEntry), header_.index_location);
    end_ = header_.index_location + empty.size() * sizeof(IndexEntry);
  }

  // Keeps the frames up to `through_step`; the index entries of the later ones are cleared (their
  // data stays, unreferenced, as a GSD file's replaced index blocks do).
  void reopen(std::int64_t through_step) {
    read_at(&header_, sizeof header_, 0);
    if (header_.magic != kMagic) foreign("no GSD magic number");
    if (std::string(header_.application, strnlen(header_.application, 64)) != kApplication) {
      foreign("written by another application");
    }
    std::vector<char> names(header_.namelist_allocated_entries * 64);
    read_at(names.data(), names.size(), header_.namelist_location);
    std::size_t at = 0;
    for (const char* name : kNames) {
      if (names.size() < at + std::strlen(name) + 1 || std::strcmp(names.data() + at, name) != 0) {
        foreign("another list of chunk names");
      }
      at += std::strlen(name) + 1;
    }
    std::vector<IndexEntry> all(header_.index_allocated_entries);
    read_at(all.data(), all.size() * sizeof(IndexEntry), header_.index_location);
    std::size_t kept = 0;
    while (kept < all.size() && all[kept].location != 0) {
      const IndexEntry& e = all[kept];
      if (e.id == kStep) {
        std::uint64_t step = 0;
        read_at(&step, sizeof step, static_cast<std::uint64_t>(e.location));
        if (static_cast<std::int64_t>(step) > through_step) break;
        last_ = static_cast<std::int64_t>(step);
        frames_ = e.frame + 1;
      } else if (e.frame >= frames_) {
        break;  // a chunk of a frame whose step is not known to be kept
      }
      ++kept;
    }
    // A frame's entries are kept whole or not at all: cut back to the last kept frame's end.
    while (kept > 0 && all[kept - 1].frame >= frames_) --kept;
    index_.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(kept));
    const std::vector<IndexEntry> cleared(all.size() - kept);
    write_at(cleared.data(), cleared.size() * sizeof(IndexEntry),
             header_.index_location + kept * sizeof(IndexEntry));
    end_ = static_cast<std::uint64_t>(::lseek(fd_, 0, SEEK_END));
  }

  void grow_index(std::size_t more) {
    std::uint64_t capacity = header_.index_allocated_entries;
    while (index_.size() + more > capacity) capacity *= 2;
    std::vector<IndexEntry> block(capacity);
    std::copy(index_.begin(), index_.end(), block.begin());
    const std::uint64_t at = end_;
    write_at(block.data(), block.size() * sizeof(IndexEntry), at);
    end_ += block.size() * sizeof(IndexEntry);
    header_.index_location = at;
    header_.index_allocated_entries = capacity;
    write_at(&header_, sizeof header_, 0);
  }

  std::vector<Chunk> frame_chunks(const TrajectoryFrame& f) const {
    const Snapshot& g = *f.grains;
    const std::uint64_t n = g.pos.size();
    const std::array<double, 3> half{0.5 * f.box[0], 0.5 * f.box[1], 0.5 * f.box[2]};
    std::vector<float> position, velocity, diameter, charge;
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        position.push_back(static_cast<float>(g.pos[i][k] - half[k]));
        velocity.push_back(static_cast<float>(g.vel[i][k]));
      }
      diameter.push_back(static_cast<float>(g.diameter[i]));
      if (!g.top.empty()) charge.push_back(static_cast<float>(g.top[i] + g.bottom[i]));
    }
    std::vector<Chunk> chunks;
    chunks.push_back(chunk(kStep, kUint64, 1, 1,
                           std::vector<std::uint64_t>{static_cast<std::uint64_t>(f.step)}));
    if (frames_ == 0)
      chunks.push_back(chunk(kDimensions, kUint8, 1, 1, std::vector<std::uint8_t>{3}));
    chunks.push_back(
        chunk(kBox, kFloat, 6, 1,
              std::vector<float>{static_cast<float>(f.box[0]), static_cast<float>(f.box[1]),
                                 static_cast<float>(f.box[2]), 0, 0, 0}));
    chunks.push_back(
        chunk(kN, kUint32, 1, 1, std::vector<std::uint32_t>{static_cast<std::uint32_t>(n)}));
    if (frames_ == 0)
      chunks.push_back(chunk(kTypes, kInt8, 1, 2, std::vector<std::int8_t>{'G', 0}));
    chunks.push_back(chunk(kPosition, kFloat, n, 3, position));
    chunks.push_back(chunk(kVelocity, kFloat, n, 3, velocity));
    chunks.push_back(chunk(kDiameter, kFloat, n, 1, diameter));
    if (!charge.empty()) chunks.push_back(chunk(kCharge, kFloat, n, 1, charge));
    chunks.push_back(chunk(kTime, kDouble, 1, 1, std::vector<double>{f.time}));
    chunks.push_back(chunk(kId, kUint32, n, 1, g.id));
    if (!charge.empty()) {
      chunks.push_back(chunk(kTop, kDouble, n, 1, g.top));
      chunks.push_back(chunk(kBottom, kDouble, n, 1, g.bottom));
    }
    chunks.push_back(chunk(kContacts, kInt32, n, 1, g.contacts));
    return chunks;
  }

  fs::path path_;
  int fd_ = -1;
  Header header_;
  std::vector<IndexEntry> index_;
  std::uint64_t frames_ = 0;
  std::uint64_t end_ = 0;
  std::optional<std::int64_t> last_;
};

}  // namespace

std::unique_ptr<TrajectoryFile> open_gsd(const fs::path& path,
                                         std::optional<std::int64_t> through_step) {
  return std::make_unique<GsdTrajectory>(path, through_step);
}

}  // namespace grainstorm::analysis
