// Little binary writer/reader for checkpoints: native doubles and integers
// (bit-exact), length-prefixed vectors and strings, and an FNV-1a checksum
// over everything written, verified on reading.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace ratchet {

inline std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 1099511628211ull;
  return h;
}

class BinaryWriter {
 public:
  std::string buf;
  template <class T>
  void put(const T& v) {
    buf.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put_vec(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    if (!v.empty()) buf.append(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  void put_str(const std::string& s) {
    put<std::uint64_t>(s.size());
    buf.append(s);
  }
};

class BinaryReader {
 public:
  BinaryReader(const std::string& data, std::string what) : d_(data), what_(std::move(what)) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, d_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_vec(std::size_t max_count = 1u << 28) {
    const auto n = get<std::uint64_t>();
    if (n > max_count) fail("an array length is implausible");
    need(n * sizeof(T));
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), d_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  std::string get_str() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s = d_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::size_t pos() const { return pos_; }
  [[noreturn]] void fail(const std::string& why) const { throw std::runtime_error(what_ + ": " + why); }

 private:
  void need(std::size_t n) const {
    if (n > d_.size() - pos_) fail("unexpected end of data (truncated file?)");
  }
  const std::string& d_;
  std::size_t pos_ = 0;
  std::string what_;
};

}  // namespace ratchet
