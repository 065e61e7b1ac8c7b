// Packets: immutable, reference-counted values with a timestamp.
//
// A packet holds any C++ value behind a shared_ptr<const void> plus a pointer to the TypeOps of
// its type (name, JSON form). Copying a packet copies a pointer; a cv::Mat inside is never
// deep-copied. An *empty* packet carries only a timestamp and means "nothing this frame".
//
// A type becomes a port type with one line next to its definition, at global scope:
//   HF_DECLARE_TYPE(HandContour, "HandContour")
// and, optionally, a JSON form: any `to_json(nlohmann::json&, const T&)` that nlohmann finds
// (ADL next to the type, or an nlohmann::adl_serializer specialisation).
// The engine never needs editing to add a type.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace hf {

// When a frame was captured. `frame` is the index the scheduler assigned (0, 1, 2, ... with no
// gaps); `capture_ns` is the steady-clock time the source produced it; `media_time_s` is the time
// inside the stream (frame / fps for files and synthetic input), which gesture timing uses.
struct Timestamp {
  int64_t frame = -1;
  int64_t capture_ns = 0;
  double media_time_s = 0.0;
  // The flush frame: one extra frame after the last, with empty source outputs, run when a node
  // of the graph asked for it (NodeSpec::flush) so it can emit what it still holds.
  bool end_of_stream = false;
};

// Per-type operations, one static instance per C++ type.
struct TypeOps {
  const char* name;
  // Writes the JSON form of the value, or is null when the type has none.
  void (*to_json)(const void* value, nlohmann::json& out);
};

// Specialised by HF_DECLARE_TYPE; an undeclared type fails to compile when used in a port.
template <class T>
struct TypeName;

// Marker type for ports that accept (or pass through) packets of any type.
struct AnyType {};

namespace detail {
template <class T>
void to_json_thunk(const void* value, nlohmann::json& out);

template <class T>
concept HasJson = requires(const T& v) {
  nlohmann::json(v);
};
}  // namespace detail

template <class T>
const TypeOps& type_ops() {
  static const TypeOps ops{TypeName<T>::value, [] {
                             if constexpr (detail::HasJson<T>)
                               return &detail::to_json_thunk<T>;
                             else
                               return static_cast<void (*)(const void*, nlohmann::json&)>(nullptr);
                           }()};
  return ops;
}

template <class T>
const char* type_name() {
  return TypeName<T>::value;
}

// True when two TypeOps describe the same type; compares names as well as addresses because a
// plugin's copy of a TypeOps instance is a different object from the engine's.
bool same_type(const TypeOps* a, const TypeOps* b);

class Packet {
 public:
  Packet() = default;

  template <class T>
  static Packet make(T value, Timestamp ts) {
    using V = std::decay_t<T>;
    Packet p;
    // Not const: a value only one packet holds can be released (moved out) by its last reader.
    p.data_ = std::make_shared<V>(std::move(value));
    p.ops_ = &type_ops<V>();
    p.ts_ = ts;
    return p;
  }
  static Packet empty(Timestamp ts) {
    Packet p;
    p.ts_ = ts;
    return p;
  }

  bool empty() const { return data_ == nullptr; }
  const Timestamp& timestamp() const { return ts_; }
  int64_t frame() const { return ts_.frame; }
  // The type name, or "empty".
  const char* type() const { return ops_ ? ops_->name : "empty"; }
  const TypeOps* ops() const { return ops_; }

  template <class T>
  bool holds() const {
    return !empty() && same_type(ops_, &type_ops<T>());
  }
  // The value; throws std::logic_error when empty or of another type.
  template <class T>
  const T& get() const {
    if (!holds<T>()) throw_bad_type(type_name<T>());
    return *static_cast<const T*>(data_.get());
  }
  // The value, or nullptr when empty; throws when it holds another type.
  template <class T>
  const T* get_if() const {
    if (empty()) return nullptr;
    if (!holds<T>()) throw_bad_type(type_name<T>());
    return static_cast<const T*>(data_.get());
  }

  // True when no other packet shares this one's value (copying a packet shares it).
  bool sole_owner() const { return data_ != nullptr && data_.use_count() == 1; }
  // Moves the value out and leaves the packet empty (same timestamp). Only for a value nothing
  // else can see any more: ProcessContext::take checks that. Throws like get().
  template <class T>
  T release() {
    if (!holds<T>()) throw_bad_type(type_name<T>());
    T v = std::move(*static_cast<T*>(const_cast<void*>(data_.get())));
    data_.reset();
    ops_ = nullptr;
    return v;
  }

  bool has_json() const { return ops_ && ops_->to_json; }
  // {"frame":..,"t":..,"type":..,"value":..}; value is null for empty packets.
  nlohmann::json to_json() const;
  // Re-stamps a packet (same payload, no copy).
  Packet with_timestamp(Timestamp ts) const {
    Packet p = *this;
    p.ts_ = ts;
    return p;
  }

 private:
  [[noreturn]] void throw_bad_type(const char* wanted) const;

  std::shared_ptr<const void> data_;
  const TypeOps* ops_ = nullptr;
  Timestamp ts_;
};

}  // namespace hf

#define HF_DECLARE_TYPE(T, NAME)               \
  template <>                                  \
  struct hf::TypeName<T> {                     \
    static constexpr const char* value = NAME; \
  };

HF_DECLARE_TYPE(hf::AnyType, "any")
HF_DECLARE_TYPE(bool, "bool")
HF_DECLARE_TYPE(int64_t, "int")
HF_DECLARE_TYPE(double, "double")
HF_DECLARE_TYPE(std::string, "string")

template <class T>
void hf::detail::to_json_thunk(const void* value, nlohmann::json& out) {
  out = nlohmann::json(*static_cast<const T*>(value));
}
