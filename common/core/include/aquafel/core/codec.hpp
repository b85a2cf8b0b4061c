#pragma once
/// A small binary record codec for journals (little-endian host order, no versioning beyond a
/// leading record tag). Reading past the end throws std::runtime_error naming the field.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "aquafel/core/messages.hpp"

namespace aquafel::codec {

class Writer {
 public:
  template <class T>
  void put(T v) {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    const auto* p = reinterpret_cast<const char*>(&v);
    out_.append(p, sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    for (const T& x : v) put(x);
  }
  void put(const Sample& s);
  void put(const VehicleState& s);
  void put(const FitReport& r);
  const std::string& str() const { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(&in) {}
  template <class T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    if (pos_ + sizeof(T) > in_->size()) throw std::runtime_error(std::string("journal record ends inside ") + what);
    T v;
    std::memcpy(&v, in_->data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_vector(const char* what) {
    const auto n = get<std::uint64_t>(what);
    if (n > in_->size()) throw std::runtime_error(std::string("journal record: bad length of ") + what);
    std::vector<T> v;
    v.reserve(n);
    for (std::uint64_t i = 0; i < n; ++i) v.push_back(get<T>(what));
    return v;
  }
  Sample sample();
  VehicleState state();
  FitReport report();
  bool at_end() const { return pos_ == in_->size(); }

 private:
  const std::string* in_;
  std::size_t pos_ = 0;
};

}  // namespace aquafel::codec
