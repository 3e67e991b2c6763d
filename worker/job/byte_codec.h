// Little-endian byte writing and bounds-checked reading for binary records (checkpoints).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace dpw {

// Appends fixed-width little-endian integers, doubles (their IEEE-754 bits) and LEB128
// varints to a byte vector. Not thread-safe.
class ByteWriter {
 public:
  // Writes into *out (appending; not owned).
  explicit ByteWriter(std::vector<uint8_t>* out) : out_(*out) {}

  // Appends the low `bytes` bytes of v, least significant first.
  void Fixed(uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  // Appends v as 8 little-endian bytes.
  void U64(uint64_t v) { Fixed(v, 8); }
  // Appends the bit pattern of d as 8 little-endian bytes.
  void F64(double d) {
    uint64_t u;
    std::memcpy(&u, &d, sizeof u);
    U64(u);
  }
  // Appends v as an unsigned LEB128 varint (7 bits a byte, low first; 1 to 10 bytes).
  void Var(uint64_t v) {
    while (v >= 0x80) {
      out_.push_back(static_cast<uint8_t>(v | 0x80));
      v >>= 7;
    }
    out_.push_back(static_cast<uint8_t>(v));
  }
  // Appends raw bytes.
  void Bytes(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    out_.insert(out_.end(), p, p + n);
  }

 private:
  std::vector<uint8_t>& out_;
};

// Reads what ByteWriter writes from a byte range, never past its end: a read that does
// not fit fails, and after the first failure every read fails and returns 0. The caller
// checks ok() (and error()) once a group of reads is done. Not thread-safe.
class ByteReader {
 public:
  // Reads [data, data + size) (not owned; must outlive the reader).
  ByteReader(const uint8_t* data, size_t size) : p_(data), end_(data + size), begin_(data) {}

  // Returns true iff no read has failed.
  bool ok() const { return error_.empty(); }
  // Returns the first failure's description ("" when ok).
  const std::string& error() const { return error_; }
  // Returns the number of bytes not yet read.
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  // Returns the offset of the next byte to read.
  size_t offset() const { return static_cast<size_t>(p_ - begin_); }
  // Marks the reader failed with `what` (the first failure is kept).
  void Fail(const std::string& what) {
    if (error_.empty()) error_ = what + " at byte " + std::to_string(offset());
    p_ = end_;
  }

  // Reads `bytes` bytes as a little-endian unsigned integer; `what` names it in errors.
  uint64_t Fixed(int bytes, const char* what) {
    if (!ok()) return 0;
    if (remaining() < static_cast<size_t>(bytes)) {
      Fail(std::string("truncated: ") + what);
      return 0;
    }
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(p_[i]) << (8 * i);
    p_ += bytes;
    return v;
  }
  // Reads 8 little-endian bytes.
  uint64_t U64(const char* what) { return Fixed(8, what); }
  // Reads a double from its 8 little-endian bytes.
  double F64(const char* what) {
    const uint64_t u = U64(what);
    double d;
    std::memcpy(&d, &u, sizeof d);
    return d;
  }
  // Reads an unsigned LEB128 varint of at most 10 bytes that fits 64 bits and is in its
  // shortest form.
  uint64_t Var(const char* what) {
    uint64_t v = 0;
    for (int i = 0; ok(); ++i) {
      if (p_ == end_) {
        Fail(std::string("truncated: ") + what);
        break;
      }
      const uint8_t b = *p_++;
      if (i == 9 && b > 1) {
        Fail(std::string("varint overflow: ") + what);
        break;
      }
      v |= static_cast<uint64_t>(b & 0x7f) << (7 * i);
      if ((b & 0x80) == 0) {
        if (b == 0 && i > 0) Fail(std::string("varint not in shortest form: ") + what);
        return ok() ? v : 0;
      }
    }
    return 0;
  }
  // Copies `n` raw bytes to `out`.
  void Bytes(void* out, size_t n, const char* what) {
    if (!ok() || n == 0) return;
    if (remaining() < n) {
      Fail(std::string("truncated: ") + what);
      return;
    }
    std::memcpy(out, p_, n);
    p_ += n;
  }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
  const uint8_t* begin_;
  std::string error_;
};

}  // namespace dpw
