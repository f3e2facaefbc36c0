#pragma once
// The byte format of the resumable integrators' save()/restore() (Dop853Integrator, TaylorIntegrator): an 8-byte
// magic, the state size and the scalar's size as uint32, then the fields as they lie in memory, the last step's
// events as a uint64 count and (t, x, index, direction) each. Bytes of this machine and build: a checkpoint, not an
// exchange format. Every read is bounds-checked, so other or truncated bytes throw InvalidParameter, never crash.

#include <cstdint>
#include <cstring>
#include <vector>

#include "gyro/errors.hpp"

namespace gyro::detail {

class SavedStateWriter {
 public:
  void raw(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    out_.insert(out_.end(), c, c + n);
  }
  template <class T>
  void put(const T& v) {
    raw(&v, sizeof v);
  }
  /// The magic, then N and sizeof(Scalar).
  template <class Scalar>
  void header(const char (&magic)[8], int n) {
    raw(magic, sizeof magic);
    put(static_cast<std::uint32_t>(n));
    put(static_cast<std::uint32_t>(sizeof(Scalar)));
  }
  template <class Event>
  void events(const std::vector<Event>& events) {
    put(static_cast<std::uint64_t>(events.size()));
    for (const auto& e : events) {
      put(e.t);
      raw(e.x.data(), sizeof(e.t) * static_cast<std::size_t>(e.x.size()));
      put(e.index);
      put(e.direction);
    }
  }
  std::vector<unsigned char> take() { return std::move(out_); }

 private:
  std::vector<unsigned char> out_;
};

class SavedStateReader {
 public:
  explicit SavedStateReader(const std::vector<unsigned char>& bytes) : b_(bytes) {}
  void raw(void* p, std::size_t n) {
    if (n > b_.size() - at_) throw InvalidParameter("saved state", "bytes from save()", "a truncated buffer");
    std::memcpy(p, b_.data() + at_, n);
    at_ += n;
  }
  template <class T>
  void get(T& v) {
    raw(&v, sizeof v);
  }
  /// Checks the magic, N and sizeof(Scalar) header() wrote. @throws InvalidParameter naming `what` otherwise.
  template <class Scalar>
  void header(const char (&magic)[8], int n, const char* what) {
    char m[8];
    std::uint32_t saved_n = 0, scalar = 0;
    raw(m, sizeof m);
    get(saved_n);
    get(scalar);
    if (std::memcmp(m, magic, sizeof m) != 0 || saved_n != static_cast<std::uint32_t>(n) || scalar != sizeof(Scalar))
      throw InvalidParameter("saved state", what, "other bytes");
  }
  template <class Event>
  void events(std::vector<Event>& events) {
    std::uint64_t n = 0;
    get(n);
    Event e{};
    const std::size_t each = sizeof(e.t) * (static_cast<std::size_t>(e.x.size()) + 1) + sizeof e.index + sizeof e.direction;
    if (n > (b_.size() - at_) / each) throw InvalidParameter("saved state", "bytes from save()", "a truncated buffer");
    events.resize(static_cast<std::size_t>(n));
    for (auto& ev : events) {
      get(ev.t);
      raw(ev.x.data(), sizeof(ev.t) * static_cast<std::size_t>(ev.x.size()));
      get(ev.index);
      get(ev.direction);
    }
  }
  std::size_t left() const { return b_.size() - at_; }
  /// @throws InvalidParameter when bytes are left over.
  void finish() const {
    if (at_ != b_.size()) throw InvalidParameter("saved state", "bytes from save()", "trailing bytes");
  }

 private:
  const std::vector<unsigned char>& b_;
  std::size_t at_ = 0;
};

}  // namespace gyro::detail
