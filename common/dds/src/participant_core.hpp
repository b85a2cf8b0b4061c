#pragma once
// Internal to aquafel_dds (includes Fast DDS): the shared state behind a Participant.
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastrtps/config.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "radio_transport.hpp"
#include "aquafel/dds/participant.hpp"

namespace aquafel::dds::detail {

/// Fast DDS's own initialAcknackDelay (ReaderTimes), kept where not on a radio.
constexpr std::chrono::milliseconds kFastDdsInitialAcknack{70};

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;  // fastdds::dds::ReturnCode_t in 3.x

/// Throws std::runtime_error("<call> failed: <code>") unless rc is OK.
void check(const ReturnCode& rc, const std::string& call);
const char* return_code_name(const ReturnCode& rc);

struct ParticipantCore {
  ParticipantCore(int domain, const std::string& name, const TransportOptions& transport,
                  const SecurityOptions& security);
  ~ParticipantCore();
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  /// The topic of the registry entry under `name` ("" = the registry's name), created on first
  /// use (one fdds::Topic per name per participant, shared by its endpoints).
  fdds::Topic* topic(Topic t, const std::string& name);
  /// The topic's type support, registered under its wire name (ROS 2's with ros2_names).
  fdds::TypeSupport type(Topic t);
  /// Where a topic's writers / readers live: the publisher (subscriber) of the identity's
  /// partition, or for an open topic (Exposure::kEchoOpen) of a secured participant one in the
  /// default partition, created on first use.
  fdds::Publisher* publisher_for(Topic t);
  fdds::Subscriber* subscriber_for(Topic t);
  /// A content-filtered topic with a unique name (deleted with delete_filtered()).
  fdds::ContentFilteredTopic* create_filtered(fdds::Topic* related, const std::string& expression,
                                              const std::vector<std::string>& parameters);
  void delete_filtered(fdds::ContentFilteredTopic* cft);

  int domain;
  std::string name;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  fdds::Publisher* open_publisher = nullptr;    ///< default partition (secured, open topics)
  fdds::Subscriber* open_subscriber = nullptr;
  /// Topic names "rt/aquafel/...", ROS 2 type names (TransportOptions::ros2_names).
  bool ros2_names = false;
  TrafficCounters traffic;

  // Discovery bookkeeping (participant listener).
  struct Listener : fdds::DomainParticipantListener {
    explicit Listener(ParticipantCore* c) : core(c) {}
    void on_participant_discovery(fdds::DomainParticipant*,
                                  eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
    void on_publisher_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
#if HAVE_SECURITY
    /// Logs a remote participant that failed authentication (Fast DDS would only ignore it).
    void onParticipantAuthentication(fdds::DomainParticipant*,
                                     eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
#endif
    ParticipantCore* core;
  };
  Listener listener{this};
  mutable std::mutex discovery_mutex;
  mutable std::condition_variable discovery_cv;
  std::set<std::string> remote;  ///< GUID prefixes of alive remote participants

  // Writer partitions (secured participants): DDS access control let each remote writer write
  // only in the partitions its identity's permissions grant, so a writer's partition says whom
  // it may speak for.
  bool secured = false;
  std::chrono::milliseconds heartbeat{kHeartbeatPeriod};  ///< reliable writers' (TransportOptions::heartbeat_ms)
  /// Readers repeat their first acknowledgement this often until the writer's first heartbeat
  /// (Fast DDS: 70 ms, with no back-off). On a radio (TransportOptions::pace_kbps) a server's
  /// readers did so for every vehicle writer while that vehicle was still learning the server's
  /// endpoints, 14 times a second each, and crowded out the very discovery data it waited for.
  std::chrono::milliseconds initial_acknack{kFastDdsInitialAcknack};
  double pace_kbps = 0.0;                         ///< TransportOptions::pace_kbps
  std::shared_ptr<detail::RadioCounters> radio;   ///< its transport's counters (paced only)
  std::map<std::string, std::string> writer_partition;  ///< writer GUID -> its (first) partition
  /// The partition of writer `guid`, waiting (bounded) for its discovery; false if unknown.
  bool partition_of(const std::string& guid, std::string& out, std::chrono::milliseconds wait);

 private:
  void destroy() noexcept;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
  std::map<Topic, fdds::TypeSupport> types_;
  int filtered_ = 0;
};

}  // namespace aquafel::dds::detail
