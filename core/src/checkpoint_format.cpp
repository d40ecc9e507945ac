#include "checkpoint_format.hpp"

#include <algorithm>
#include <cstring>
#include <string>

namespace grainstorm {

namespace {

constexpr char kMagic[8] = {'\x89', 'G', 'S', 'C', 'K', 'P', 'T', '\n'};
constexpr std::uint32_t kByteOrder = 0x01020304;

struct Header {
  char magic[8];
  std::uint32_t version;
  std::uint32_t byte_order;
  std::uint64_t scene_fingerprint;
  std::int64_t step;
  std::int64_t frames;
  std::uint64_t body_bytes;
  std::uint64_t checksum;
};
static_assert(sizeof(Header) == kCheckpointHeaderBytes);

// FNV-1a, for the scene fingerprint's fields.
class Fnv {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) hash_ = (hash_ ^ p[k]) * 0x100000001b3ULL;
  }
  template <class T>
  void add(const T& value) {
    bytes(&value, sizeof(T));
  }
  void add(const std::string& text) {
    add(text.size());
    bytes(text.data(), text.size());
  }
  template <class T>
  void add(const std::optional<T>& value) {
    add(value.has_value());
    if (value) add(*value);
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

// A 64-bit multiply-xorshift hash of 8-byte words in four independent lanes: 10.8 GB/s on the test
// machine (an 11 MB checkpoint in 1.0 ms), where byte-wise FNV-1a made up most of the 22.9 ms
// that taking a 54 000-grain bed's checkpoint cost. It catches a torn or damaged file; it is no
// defence against a forged one.
std::uint64_t checksum(std::string_view body) {
  constexpr std::uint64_t kMul = 0xff51afd7ed558ccdULL;
  std::uint64_t lane[4] = {0x9e3779b97f4a7c15ULL, 0xbf58476d1ce4e5b9ULL, 0x94d049bb133111ebULL,
                           0xc4ceb9fe1a85ec53ULL};
  const auto mix = [](std::uint64_t h, std::uint64_t word) {
    h = (h ^ word) * kMul;
    return h ^ (h >> 32);
  };
  std::size_t at = 0;
  for (; at + 32 <= body.size(); at += 32) {
    for (int k = 0; k < 4; ++k) {
      std::uint64_t word;
      std::memcpy(&word, body.data() + at + 8 * k, 8);
      lane[k] = mix(lane[k], word);
    }
  }
  std::uint64_t h = body.size();
  for (const std::uint64_t l : lane) h = mix(h, l);
  for (; at < body.size(); at += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, body.data() + at, std::min<std::size_t>(8, body.size() - at));
    h = mix(h, word);
  }
  return mix(h, 0);
}

// Each struct of the scene, field by field (no padding bytes are hashed).
void add(Fnv& f, const Box& b) {
  f.add(b.x), f.add(b.y), f.add(b.sides), f.add(b.lid);
}
void add(Fnv& f, const InitialGrain& g) {
  for (const double v : g.pos) f.add(v);
  for (const double v : g.vel) f.add(v);
  f.add(g.diameter), f.add(g.top), f.add(g.bottom);
}
void add(Fnv& f, const Grains& g) {
  f.add(g.count), f.add(g.polydispersity), f.add(g.initial.size());
  for (const auto& grain : g.initial) add(f, grain);
}
void add(Fnv& f, const Contact& c) {
  f.add(c.model), f.add(c.restitution), f.add(c.stiffness), f.add(c.clamp);
}
void add(Fnv& f, const Effects& e) {
  f.add(e.gravity.has_value());
  if (e.gravity) f.add(e.gravity->g);
  f.add(e.splash_floor.has_value());
  if (e.splash_floor) f.add(e.splash_floor->v0);
  f.add(e.vibrating_floor.has_value());
  if (e.vibrating_floor) f.add(e.vibrating_floor->amplitude), f.add(e.vibrating_floor->frequency);
  f.add(e.field.has_value());
  if (e.field) f.add(e.field->levitation_charge);
  f.add(e.charging.has_value());
  if (e.charging) f.add(e.charging->rule);
  f.add(e.levitation_removal.has_value());
  if (e.levitation_removal) f.add(e.levitation_removal->reentry);
}
void add(Fnv& f, const Run& r) {  // all but steps
  f.add(r.steps_per_contact), f.add(r.dt), f.add(r.accuracy), f.add(r.warmup_steps);
  f.add(r.skin), f.add(r.threads), f.add(r.until_plateau.has_value());
  if (const auto& p = r.until_plateau) {
    f.add(p->metric), f.add(p->tolerance), f.add(p->sustain), f.add(p->min_frames);
    f.add(p->warmup_fraction);
  }
}
void add(Fnv& f, const Output& o) {
  f.add(o.every), f.add(o.levitation_window[0]), f.add(o.levitation_window[1]);
  f.add(o.histogram_bins), f.add(o.histogram_range.has_value());
  if (o.histogram_range) f.add((*o.histogram_range)[0]), f.add((*o.histogram_range)[1]);
  f.add(o.profile_slice), f.add(o.profile_height);
}

std::string size_text(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " byte" : " bytes");
}

}  // namespace

std::uint64_t scene_fingerprint(const Scene& s) {
  Fnv f;
  f.add(s.version), f.add(s.name), f.add(s.seed);
  add(f, s.box), add(f, s.grains), add(f, s.contact), add(f, s.effects), add(f, s.run);
  add(f, s.output);
  return f.value();
}

void seal_checkpoint(const CheckpointInfo& info, std::string& checkpoint) {
  const std::string_view body = std::string_view(checkpoint).substr(sizeof(Header));
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.version = kCheckpointVersion;
  h.byte_order = kByteOrder;
  h.scene_fingerprint = info.scene_fingerprint;
  h.step = info.step;
  h.frames = info.frames;
  h.body_bytes = body.size();
  h.checksum = checksum(body);
  std::memcpy(checkpoint.data(), &h, sizeof h);
}

CheckpointInfo inspect_checkpoint(std::string_view bytes) {
  Header h{};
  if (bytes.size() < sizeof h) {
    if (bytes.size() >= sizeof kMagic && std::memcmp(bytes.data(), kMagic, sizeof kMagic) == 0)
      throw CheckpointError("checkpoint is truncated: " + size_text(bytes.size()) +
                            ", shorter than its header");
    throw CheckpointError("not a grainstorm checkpoint");
  }
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
    throw CheckpointError("not a grainstorm checkpoint");
  if (h.byte_order != kByteOrder)
    throw CheckpointError("checkpoint was written on a machine of the other byte order");
  if (h.version != kCheckpointVersion)
    throw CheckpointError("checkpoint format version " + std::to_string(h.version) +
                          "; this build reads version " + std::to_string(kCheckpointVersion));
  const std::size_t body = bytes.size() - sizeof h;
  if (body < h.body_bytes)
    throw CheckpointError("checkpoint is truncated: " + size_text(body) + " of its " +
                          size_text(h.body_bytes) + " of state");
  if (body > h.body_bytes)
    throw CheckpointError("checkpoint has " + size_text(body - h.body_bytes) + " past its end");
  if (checksum(bytes.substr(sizeof h)) != h.checksum)
    throw CheckpointError("checkpoint is damaged: its checksum does not match its contents");
  return {h.version, h.scene_fingerprint, h.step, h.frames};
}

std::string_view checkpoint_body(std::string_view checkpoint) {
  return checkpoint.substr(kCheckpointHeaderBytes);
}

}  // namespace grainstorm
