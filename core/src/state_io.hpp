// The byte stream of a checkpoint's body: each stateful part of a simulation writes its members
// with put() and reads them back in the same order with get(). Values are written as their bytes
// (a checkpoint is read back on the machine kind that wrote it: the header records the byte order
// and the sizes that matter); a vector is its length, then its elements. The reader checks every
// length against what is left, so a truncated or garbled body is a CheckpointError, never a read
// past the end or a huge allocation.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "grainstorm/checkpoint.hpp"

namespace grainstorm {

class StateWriter {
 public:
  // `reserved` zero bytes first: room for a header written once the rest is known.
  explicit StateWriter(std::size_t reserved = 0) : bytes_(reserved, '\0') {}

  template <class... T>
  void put(const T&... values) {
    (put_one(values), ...);
  }

  std::string take() { return std::move(bytes_); }

 private:
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void put_one(const T& value) { bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T)); }
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void put_one(const std::vector<T>& values) {
    put_one(static_cast<std::uint64_t>(values.size()));
    bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  void put_one(const std::string& text) {
    put_one(static_cast<std::uint64_t>(text.size()));
    bytes_.append(text);
  }

  std::string bytes_;
};

class StateReader {
 public:
  explicit StateReader(std::string_view bytes) : bytes_(bytes) {}

  template <class... T>
  void get(T&... values) {
    (get_one(values), ...);
  }
  // A count of items of at least `item_bytes` each, refused when the rest cannot hold them.
  std::size_t length(std::size_t item_bytes) {
    std::uint64_t n = 0;
    get_one(n);
    if (item_bytes > 0 && n > left() / item_bytes) throw CheckpointError("checkpoint is truncated");
    return static_cast<std::size_t>(n);
  }
  std::size_t left() const { return bytes_.size() - at_; }

 private:
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void get_one(T& value) { std::memcpy(&value, take(sizeof(T)), sizeof(T)); }
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void get_one(std::vector<T>& values) {
    const std::size_t n = length(sizeof(T));
    values.resize(n);
    if (n > 0) std::memcpy(values.data(), take(n * sizeof(T)), n * sizeof(T));
  }
  void get_one(std::string& text) {
    const std::size_t n = length(1);
    text.assign(take(n), n);
  }
  const char* take(std::size_t n) {
    if (n > left()) throw CheckpointError("checkpoint is truncated");
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }

  std::string_view bytes_;
  std::size_t at_ = 0;
};

}  // namespace grainstorm
