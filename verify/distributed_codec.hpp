// Byte encoding of the boxes and per-box outcomes that ranks exchange in a distributed run.
//
// Doubles travel as their bit patterns (memcpy), so a decoded box or bound is the very same double
// on every rank: the merged result is bit-identical to a single-process run. Interval bounds are
// rebuilt without rounding or checks. The format is private to one run (all ranks run the same
// binary), not a file format.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "verify/branch_and_bound.hpp"

namespace sliver::verify::distributed {

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::byte>& out) : out_(out) {}
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &value, sizeof(T));
  }
  void put_box(const Box& box) {
    put<std::uint64_t>(box.size());
    for (const Interval& x : box) {
      put(x.lower());
      put(x.upper());
    }
  }
  void put_doubles(const std::vector<double>& v) {
    put<std::uint64_t>(v.size());
    for (double x : v) put(x);
  }
  void put_witness(const std::optional<Witness>& w) {
    put<std::uint8_t>(w ? 1 : 0);
    if (!w) return;
    put_doubles(w->point);
    put(w->value_lower);
  }

 private:
  std::vector<std::byte>& out_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::vector<std::byte>& in) : in_(in) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (at_ + sizeof(T) > in_.size()) throw std::runtime_error("distributed run: truncated message");
    T value;
    std::memcpy(&value, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  Box get_box() {
    Box box(get<std::uint64_t>());
    for (Interval& x : box) {
      const double lo = get<double>(), hi = get<double>();
      x = Interval(lo, hi, true);
    }
    return box;
  }
  std::vector<double> get_doubles() {
    std::vector<double> v(get<std::uint64_t>());
    for (double& x : v) x = get<double>();
    return v;
  }
  std::optional<Witness> get_witness() {
    if (get<std::uint8_t>() == 0) return std::nullopt;
    Witness w;
    w.point = get_doubles();
    w.value_lower = get<double>();
    return w;
  }

 private:
  const std::vector<std::byte>& in_;
  std::size_t at_ = 0;
};

inline void encode(ByteWriter& w, const BoxOutcome& o) {
  w.put<std::uint8_t>(static_cast<std::uint8_t>(o.verdict));
  w.put(o.sup);
  w.put_witness(o.witness);
  w.put<std::uint64_t>(o.split_dim);
  w.put<std::uint64_t>(o.children.size());
  for (const Box& c : o.children) w.put_box(c);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(o.method));
}

inline void decode(ByteReader& r, BoxOutcome& o) {
  o.verdict = static_cast<BoxVerdict>(r.get<std::uint8_t>());
  o.sup = r.get<double>();
  o.witness = r.get_witness();
  o.split_dim = r.get<std::uint64_t>();
  o.children.resize(r.get<std::uint64_t>());
  for (Box& c : o.children) c = r.get_box();
  o.method = static_cast<LeafMethod>(r.get<std::uint8_t>());
}

}  // namespace sliver::verify::distributed
