#pragma once
/// RAII DDS participant: one DomainParticipant with one Publisher and one Subscriber, the topics
/// of the registry created on first use, and the participant's traffic counters. Light header.
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>

#include "aquafel/dds/security.hpp"
#include "aquafel/dds/topics.hpp"
#include "aquafel/dds/traffic.hpp"
#include "aquafel/dds/transport.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace aquafel::dds {

namespace detail {
struct ParticipantCore;
}

/// Fast DDS delivers between participants of one process without the transport by default
/// ("intraprocess"). Tests switch it off to exercise the transport; call before creating
/// participants (process-wide setting).
void set_intraprocess_delivery(bool enabled);

class Participant {
 public:
  /// `domain` 0..232. Throws std::invalid_argument for bad transport options (naming the
  /// problem) and std::runtime_error when a Fast DDS call fails (naming the call).
  /// Never loads DEFAULT_FASTRTPS_PROFILES.xml from the working directory.
  /// `security.enabled`: DDS Security (PKI-DH, Access-Permissions, AES-GCM-GMAC) with the files
  /// of `security`, checked first (std::invalid_argument naming each bad file and why); the
  /// publisher writes in `security.partition`, the subscriber reads every role's partition.
  Participant(int domain, const std::string& name, const TransportOptions& transport = {},
              const SecurityOptions& security = {});
  /// Drops this handle; the DDS entities are deleted when the last Writer/Reader created from
  /// the participant is gone too (endpoints keep the participant alive).
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int domain() const;
  const std::string& name() const;
  TrafficCounters& traffic();
  TrafficReport traffic_report() const;

  /// Remote participants currently discovered (alive).
  std::size_t discovered_participants() const;
  /// Security is on (readers then know each sample's writer partition).
  bool secured() const;
  /// Waits (bounded) until at least `n` remote participants are discovered.
  bool wait_for_participants(std::size_t n, std::chrono::milliseconds timeout) const;

  /// Announces this participant to every known participant and initial peer now (a new
  /// version of its user data; Fast DDS sends the announcement at once). A secured participant
  /// that starts after us cannot authenticate with us until it hears our announcement, and
  /// Fast DDS 2.9 answers a newcomer only after authentication: without this it would wait up
  /// to a whole announcement period. Not from a Fast DDS callback.
  void announce();

  /// The Fast DDS participant, for what the adapter does not cover.
  eprosima::fastdds::dds::DomainParticipant* native() const;
  const std::shared_ptr<detail::ParticipantCore>& core() const { return core_; }

 private:
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace aquafel::dds
