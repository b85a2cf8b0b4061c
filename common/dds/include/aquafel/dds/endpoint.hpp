#pragma once
/// Typed RAII endpoints over the topic registry: Writer<Idl> and Reader<Idl> for the IDL types of
/// topics.hpp. The templates are thin wrappers over type-erased cores compiled once in the
/// adapter, so this header has no Fast DDS includes (include the generated IDL headers, e.g.
/// through aquafel/dds/idl.hpp or convert.hpp, for the sample types).
///
/// An endpoint keeps its participant's DDS entities alive, so endpoints and the Participant may
/// be destroyed in any order.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "aquafel/dds/participant.hpp"
#include "aquafel/dds/topics.hpp"

namespace aquafel::dds {

struct WriterOptions {
  /// "" = the registry's topic name; otherwise a topic of the same type and QoS under this name
  /// (e.g. one model topic per zone).
  std::string topic_name;
};

struct ReaderOptions {
  std::string topic_name;  ///< as WriterOptions::topic_name
  /// Content filter (DDS-SQL over the IDL fields), e.g. "learner = %0". Fast DDS evaluates it in
  /// the writers, so filtered-out samples are not sent to this reader at all. "" = no filter.
  std::string filter;
  std::vector<std::string> filter_parameters;
};

/// What a secured participant knows of a received sample's writer: its partition, which DDS
/// access control granted to the writer's authenticated identity.
struct WriterFacts {
  bool secured = false;  ///< the participant is secured (otherwise nothing is known)
  bool known = false;    ///< the writer's partition was discovered
  std::string partition;
};

namespace detail {

class WriterCore {
 public:
  WriterCore(const Participant& participant, Topic topic, const WriterOptions& options);
  ~WriterCore();
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  bool write(const void* sample);
  std::size_t matched() const;
  bool wait_for_readers(std::size_t n, std::chrono::milliseconds timeout) const;
  bool wait_for_acks(std::chrono::milliseconds timeout) const;
  const std::string& topic_name() const;
  /// Exact serialized payload size of a sample (CDR + 4-byte encapsulation).
  std::uint32_t serialized_size(const void* sample) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class ReaderCore {
 public:
  /// Called on a Fast DDS thread with each valid sample taken; the sink may move from it.
  using Sink = std::function<void(void* sample, const WriterFacts& writer)>;
  ReaderCore(const Participant& participant, Topic topic, const ReaderOptions& options, Sink sink);
  ~ReaderCore();
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  std::size_t matched() const;
  bool wait_for_writers(std::size_t n, std::chrono::milliseconds timeout) const;
  const std::string& topic_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace detail

/// Writer of one IDL type on its registry topic.
template <class Idl>
class Writer {
 public:
  explicit Writer(const Participant& participant, const WriterOptions& options = {})
      : core_(participant, TopicOf<Idl>::value, options) {}

  /// Writes (counted in the participant's traffic on success). False when Fast DDS refuses
  /// (e.g. a full keep-all history that stays full for the blocking time).
  bool write(const Idl& sample) { return core_.write(&sample); }
  /// Readers currently matched.
  std::size_t matched() const { return core_.matched(); }
  /// Waits (bounded) until at least `n` readers are matched (lock-step startup).
  bool wait_for_readers(std::size_t n, std::chrono::milliseconds timeout) const {
    return core_.wait_for_readers(n, timeout);
  }
  /// Waits (bounded) until every matched reliable reader acknowledged everything written.
  bool wait_for_acks(std::chrono::milliseconds timeout) const { return core_.wait_for_acks(timeout); }
  const std::string& topic_name() const { return core_.topic_name(); }
  std::uint32_t serialized_size(const Idl& sample) const { return core_.serialized_size(&sample); }

 private:
  detail::WriterCore core_;
};

/// Reader of one IDL type: a listener copies every received sample into a queue (and returns at
/// once); the role drains it with take(). The queue is unbounded: take regularly.
template <class Idl>
class Reader {
 public:
  explicit Reader(const Participant& participant, const ReaderOptions& options = {})
      : core_(participant, TopicOf<Idl>::value, options,
              [this](void* sample, const WriterFacts&) { push(std::move(*static_cast<Idl*>(sample))); }) {}
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Appends every queued sample to `out` (arrival order); returns how many.
  std::size_t take(std::vector<Idl>& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::size_t n = queue_.size();
    out.reserve(out.size() + n);
    for (auto& s : queue_) out.push_back(std::move(s));
    queue_.clear();
    return n;
  }
  /// Waits (bounded) until a sample is queued; true if one is.
  bool wait(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [this] { return !queue_.empty(); });
  }
  /// Takes until `n` samples were appended by this call or `timeout` passed; returns how many.
  std::size_t take_n(std::vector<Idl>& out, std::size_t n, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::size_t got = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    while (got < n) {
      if (!cv_.wait_until(lock, deadline, [this] { return !queue_.empty(); })) break;
      while (!queue_.empty() && got < n) {
        out.push_back(std::move(queue_.front()));
        queue_.pop_front();
        ++got;
      }
    }
    return got;
  }
  std::size_t available() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
  }
  /// Writers currently matched.
  std::size_t matched() const { return core_.matched(); }
  bool wait_for_writers(std::size_t n, std::chrono::milliseconds timeout) const {
    return core_.wait_for_writers(n, timeout);
  }
  const std::string& topic_name() const { return core_.topic_name(); }

 private:
  void push(Idl&& sample) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(sample));
    }
    cv_.notify_all();
  }

  // Declared before core_: the listener may deliver while core_ is being constructed, and
  // core_ (destroyed first) stops it before these go.
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Idl> queue_;
  detail::ReaderCore core_;
};

}  // namespace aquafel::dds
