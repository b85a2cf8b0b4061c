// Type-erased writer / reader cores and the translation of the registry's QoS into Fast DDS QoS.
#include "aquafel/dds/endpoint.hpp"

#include <atomic>
#include <cstdio>
#include <sstream>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "participant_core.hpp"

namespace aquafel::dds {

namespace fdds = eprosima::fastdds::dds;
using detail::ReturnCode;

namespace {

eprosima::fastrtps::Duration_t duration(std::chrono::milliseconds ms) {
  return eprosima::fastrtps::Duration_t(static_cast<double>(ms.count()) / 1e3);
}

template <class Qos>
void common_qos(const TopicSpec& s, Qos& q) {
  q.reliability().kind = s.reliability == Reliability::kReliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                                 : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = s.durability == Durability::kTransientLocal ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                    : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = s.history == History::kKeepAll ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = s.depth;
  q.resource_limits().max_samples = s.max_samples;
  q.resource_limits().max_instances = s.max_instances;
  q.resource_limits().max_samples_per_instance = s.max_samples_per_instance;
  // Every sample goes through the participant's transport (measured, and no /dev/shm files):
  // Fast DDS would otherwise use data sharing for plain types on one host.
  q.data_sharing().off();
}

// Repairs answer at once: the reader's acknowledgement of a heartbeat and the writer's resend
// of what it NACKs (Fast DDS waits 5 ms each by default, which a lock-step command at 20 % loss
// pays once or twice per lost answer). Only lost data makes these messages.
fdds::DataWriterQos writer_qos(const TopicSpec& s, std::chrono::milliseconds heartbeat) {
  fdds::DataWriterQos q;  // from scratch, not from (XML) default profiles
  common_qos(s, q);
  q.reliable_writer_qos().times.heartbeatPeriod = duration(heartbeat);
  q.reliable_writer_qos().times.nackResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
  return q;
}

// Keyed topics whose samples are larger than a message (a zone node's exploration data, a zone
// model: tens of KB in fragments of max_message_size). Fast DDS 2.9.1's keep-last reader history
// puts a keyed sample in its instance at the first fragment, and under loss a newer sample can
// evict the incomplete one that a repair then re-creates: its instance lost track of it, and
// DataReaderHistory::update_instance_nts asserts (a zone node aborted, SIGABRT, at 20 % loss in
// CI; eProsima fixed keyed fragments in #4261, after 2.9). A keep-all reader never evicts; the
// roles take every sample at once and keep the newest, so nothing else changes.
bool keyed_and_fragmented(const TopicSpec& s) {
  return s.keyed && s.history == History::kKeepLast && (s.topic == Topic::kExploration || s.topic == Topic::kModel);
}

fdds::DataReaderQos reader_qos(const TopicSpec& s, std::chrono::milliseconds initial_acknack) {
  fdds::DataReaderQos q;
  common_qos(s, q);
  if (keyed_and_fragmented(s)) q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.reliable_reader_qos().times.heartbeatResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
  q.reliable_reader_qos().times.initialAcknackDelay = duration(initial_acknack);
  return q;
}

// Waits on an atomic counter with a condition variable (bounded).
struct MatchCounter {
  std::atomic<std::size_t> count{0};
  std::mutex mutex;
  std::condition_variable cv;
  void set(int current) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      count = current < 0 ? 0 : static_cast<std::size_t>(current);
    }
    cv.notify_all();
  }
  bool wait(std::size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex);
    return cv.wait_for(lock, timeout, [&] { return count.load() >= n; });
  }
};

}  // namespace

namespace detail {

// ---- writer ----------------------------------------------------------------------------------

struct WriterCore::Impl : fdds::DataWriterListener {
  std::shared_ptr<ParticipantCore> core;
  fdds::TypeSupport type;
  std::string topic_name;
  fdds::Publisher* publisher = nullptr;
  fdds::DataWriter* writer = nullptr;
  MatchCounter matched;

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& info) override {
    matched.set(info.current_count);
  }
};

WriterCore::WriterCore(const Participant& participant, Topic topic, const WriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->core = participant.core();
  ParticipantCore& core = *impl_->core;
  fdds::Topic* t = core.topic(topic, options.topic_name);
  impl_->type = core.type(topic);
  impl_->topic_name = t->get_name();
  impl_->publisher = core.publisher_for(topic);
  impl_->writer = impl_->publisher->create_datawriter(t, writer_qos(topic_spec(topic), core.heartbeat), impl_.get(),
                                                    fdds::StatusMask::publication_matched());
  if (impl_->writer == nullptr) throw std::runtime_error("Fast DDS create_datawriter(" + impl_->topic_name + ") failed");
}

WriterCore::~WriterCore() {
  if (impl_->writer != nullptr) {
    ReturnCode rc = impl_->publisher->delete_datawriter(impl_->writer);
    if (rc != ReturnCode::RETCODE_OK) {
      std::fprintf(stderr, "aquafel::dds: delete_datawriter(%s) failed: %s\n", impl_->topic_name.c_str(),
                   return_code_name(rc));
    }
  }
}

std::uint32_t WriterCore::serialized_size(const void* sample) const {
  return impl_->type->getSerializedSizeProvider(const_cast<void*>(sample))();
}

bool WriterCore::write(const void* sample) {
  const std::uint32_t bytes = serialized_size(sample);
  if (!impl_->writer->write(const_cast<void*>(sample))) return false;
  impl_->core->traffic.add_sent(impl_->topic_name, bytes);
  return true;
}

std::size_t WriterCore::matched() const { return impl_->matched.count.load(); }

bool WriterCore::wait_for_readers(std::size_t n, std::chrono::milliseconds timeout) const {
  return impl_->matched.wait(n, timeout);
}

bool WriterCore::wait_for_acks(std::chrono::milliseconds timeout) const {
  return impl_->writer->wait_for_acknowledgments(duration(timeout)) == ReturnCode::RETCODE_OK;
}

const std::string& WriterCore::topic_name() const { return impl_->topic_name; }

// ---- reader ----------------------------------------------------------------------------------

struct ReaderCore::Impl : fdds::DataReaderListener {
  std::shared_ptr<ParticipantCore> core;
  fdds::TypeSupport type;
  std::string topic_name;
  Sink sink;
  fdds::ContentFilteredTopic* filtered = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  fdds::DataReader* reader = nullptr;
  MatchCounter matched;
  void* buffer = nullptr;
  std::mutex callback_mutex;  // held while delivering; closing takes it so no delivery outlives us
  bool closed = false;

  void on_data_available(fdds::DataReader* r) override {
    std::lock_guard<std::mutex> lock(callback_mutex);
    if (closed) return;
    fdds::SampleInfo info;
    while (r->take_next_sample(buffer, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;  // disposal / unregistration notices
      core->traffic.add_received(topic_name, type->getSerializedSizeProvider(buffer)());
      WriterFacts writer;
      if (core->secured) {
        writer.secured = true;
        std::ostringstream guid;
        guid << info.sample_identity.writer_guid();
        // The writer's discovery may trail its first sample by a moment: wait for it (bounded).
        writer.known = core->partition_of(guid.str(), writer.partition, std::chrono::milliseconds(1000));
      }
      sink(buffer, writer);
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& info) override {
    matched.set(info.current_count);
  }
};

ReaderCore::ReaderCore(const Participant& participant, Topic topic, const ReaderOptions& options, Sink sink)
    : impl_(std::make_unique<Impl>()) {
  impl_->core = participant.core();
  impl_->sink = std::move(sink);
  ParticipantCore& core = *impl_->core;
  fdds::Topic* t = core.topic(topic, options.topic_name);
  impl_->type = core.type(topic);
  impl_->topic_name = t->get_name();
  impl_->subscriber = core.subscriber_for(topic);  // may throw: nothing is held yet
  fdds::TopicDescription* description = t;
  if (!options.filter.empty()) {  // may throw (a bad expression): nothing is held yet
    impl_->filtered = core.create_filtered(t, options.filter, options.filter_parameters);
    description = impl_->filtered;
  }
  impl_->buffer = impl_->type->createData();
  impl_->reader = impl_->subscriber->create_datareader(
      description, reader_qos(topic_spec(topic), core.initial_acknack), impl_.get(),
      fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
  if (impl_->reader == nullptr) {
    core.delete_filtered(impl_->filtered);
    impl_->type->deleteData(impl_->buffer);
    throw std::runtime_error("Fast DDS create_datareader(" + impl_->topic_name + ") failed");
  }
}

ReaderCore::~ReaderCore() {
  {
    std::lock_guard<std::mutex> lock(impl_->callback_mutex);
    impl_->closed = true;
  }
  ReturnCode rc = impl_->subscriber->delete_datareader(impl_->reader);
  if (rc != ReturnCode::RETCODE_OK) {
    std::fprintf(stderr, "aquafel::dds: delete_datareader(%s) failed: %s\n", impl_->topic_name.c_str(),
                 return_code_name(rc));
  }
  impl_->core->delete_filtered(impl_->filtered);
  impl_->type->deleteData(impl_->buffer);
}

std::size_t ReaderCore::matched() const { return impl_->matched.count.load(); }

bool ReaderCore::wait_for_writers(std::size_t n, std::chrono::milliseconds timeout) const {
  return impl_->matched.wait(n, timeout);
}

const std::string& ReaderCore::topic_name() const { return impl_->topic_name; }

}  // namespace detail
}  // namespace aquafel::dds
