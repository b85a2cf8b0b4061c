// Transport profiles, the participant core (entities, topics, types, discovery bookkeeping).
#include "radio_transport.hpp"
#include "aquafel_idl/all_support.h"  // every IDL file's type supports and TypeObjects
#include <arpa/inet.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "participant_core.hpp"
#include "aquafel/core/types.hpp"

namespace aquafel::dds {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;
using detail::check;
using detail::ReturnCode;

// ---- transport profiles ----------------------------------------------------------------------

namespace {

bool is_ipv4(const std::string& a) {
  in_addr addr{};
  return inet_pton(AF_INET, a.c_str(), &addr) == 1;
}
bool is_loopback_ipv4(const std::string& a) { return is_ipv4(a) && a.rfind("127.", 0) == 0; }

frtps::Locator_t udp_locator(const std::string& address) {
  frtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, address);
  loc.port = 0;  // 0 = the well-known port of the participant id (initial peers: every id of the range)
  return loc;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Unicast-only UDPv4: the transport bound to `interfaces`, the participant's metatraffic and
// user-data unicast locators on those addresses (an explicit metatraffic unicast list stops
// Fast DDS from adding its default multicast locators), and the initial peers.
void apply_udp(const TransportOptions& o, const std::vector<std::string>& interfaces,
               const std::vector<std::string>& peers, fdds::DomainParticipantQos& qos) {
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = interfaces;
  udp->maxMessageSize = o.max_message_size;
  udp->sendBufferSize = o.socket_buffer;
  udp->receiveBufferSize = o.socket_buffer;
  udp->maxInitialPeersRange = static_cast<std::uint32_t>(o.max_initial_peers_range);
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(udp);
  qos.transport().send_socket_buffer_size = o.socket_buffer;
  qos.transport().listen_socket_buffer_size = o.socket_buffer;

  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.initialPeersList.clear();
  qos.wire_protocol().default_multicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.clear();
  for (const auto& a : interfaces) {
    builtin.metatrafficUnicastLocatorList.push_back(udp_locator(a));
    qos.wire_protocol().default_unicast_locator_list.push_back(udp_locator(a));
  }
  for (const auto& p : peers) builtin.initialPeersList.push_back(udp_locator(p));
  builtin.avoid_builtin_multicast = true;
}

void apply_shm(const TransportOptions& o, fdds::DomainParticipantQos& qos) {
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->segment_size(std::max<std::uint32_t>(o.socket_buffer, 512u * 1024u));
  shm->maxInitialPeersRange = static_cast<std::uint32_t>(o.max_initial_peers_range);
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(shm);
  // Empty locator lists: Fast DDS fills in shared-memory locators (the only transport).
}

std::once_flag g_xml_once;

// Fast DDS loads DEFAULT_FASTRTPS_PROFILES.xml from the working directory on first use unless
// SKIP_DEFAULT_XML_FILE=1: set it before the factory reads profiles. An explicit
// FASTRTPS_DEFAULT_PROFILES_FILE is still honoured by Fast DDS, but the adapter never builds QoS
// from default profiles, so neither file changes a participant made here.
void skip_default_xml() {
  std::call_once(g_xml_once, [] { ::setenv("SKIP_DEFAULT_XML_FILE", "1", 1); });
}

}  // namespace

const std::vector<std::string>& transport_profiles() {
  static const std::vector<std::string> names = {"localhost", "shm", "udp", "xml"};
  return names;
}

std::vector<std::string> validate(const TransportOptions& o) {
  std::vector<std::string> p;
  const auto& names = transport_profiles();
  if (std::find(names.begin(), names.end(), o.profile) == names.end()) {
    p.push_back("unknown transport profile '" + o.profile + "' (known: " + join(names) + ")");
    return p;
  }
  if (!(o.pace_kbps == 0 || (o.pace_kbps >= 8 && o.pace_kbps <= 1e6)))
    p.push_back("pace_kbps must be 0 (off) or in 8..1000000 kbit/s, got " + std::to_string(o.pace_kbps));
  if (o.pace_kbps > 0 && o.heartbeat_ms < 250)
    p.push_back("pace_kbps (a radio link) needs heartbeat_ms of at least 250 ms, about a radio's round trip, got " +
                std::to_string(o.heartbeat_ms) + " ms");
  if (o.pace_kbps > 0 && o.profile != "udp" && o.profile != "localhost")
    p.push_back("pace_kbps needs the udp or localhost transport, not '" + o.profile + "'");
  if (o.heartbeat_ms < 1 || o.heartbeat_ms > 3000)
    p.push_back("heartbeat_ms must be in 1..3000 ms, got " + std::to_string(o.heartbeat_ms));
  if (o.max_initial_peers_range < 1 || o.max_initial_peers_range > 120) {
    p.push_back("max_initial_peers_range must be in 1..120, got " + std::to_string(o.max_initial_peers_range));
  }
  if (o.max_message_size < 600 || o.max_message_size > 65500) {
    p.push_back("max_message_size must be in 600..65500, got " + std::to_string(o.max_message_size));
  }
  if (o.socket_buffer < o.max_message_size) p.push_back("socket_buffer smaller than max_message_size");
  if (!(o.announcement_s >= 0.1 && o.announcement_s <= 600))
    p.push_back("announcement_s must be in 0.1..600 s, got " + std::to_string(o.announcement_s));
  if (o.initial_announcements < 0 || o.initial_announcements > 100)
    p.push_back("initial_announcements must be in 0..100, got " + std::to_string(o.initial_announcements));
  if (!(o.initial_announcement_s >= 0.01 && o.initial_announcement_s <= o.announcement_s))
    p.push_back("initial_announcement_s must be in 0.01 s..announcement_s, got " + std::to_string(o.initial_announcement_s));
  if (o.profile == "localhost") {
    for (const auto& a : o.interfaces) {
      if (!is_loopback_ipv4(a)) p.push_back("localhost profile: interface '" + a + "' is not a 127.x address");
    }
    for (const auto& a : o.initial_peers) {
      if (!is_loopback_ipv4(a)) p.push_back("localhost profile: initial peer '" + a + "' is not a 127.x address");
    }
  } else if (o.profile == "udp") {
    if (o.interfaces.empty()) p.push_back("udp profile needs interfaces (IPv4 addresses to bind)");
    if (o.initial_peers.empty()) p.push_back("udp profile needs initial_peers (IPv4 addresses; no multicast)");
    for (const auto& a : o.interfaces) {
      if (!is_ipv4(a) || a == "0.0.0.0") p.push_back("udp profile: interface '" + a + "' is not an IPv4 address");
    }
    for (const auto& a : o.initial_peers) {
      if (!is_ipv4(a) || a == "0.0.0.0") p.push_back("udp profile: initial peer '" + a + "' is not an IPv4 address");
    }
  } else if (o.profile == "xml") {
    if (o.xml_file.empty() || o.xml_profile.empty()) p.push_back("xml profile needs xml_file and xml_profile");
  }
  return p;
}

void apply_transport(const TransportOptions& o, fdds::DomainParticipantQos& qos) {
  const auto problems = validate(o);
  if (!problems.empty()) {
    throw std::invalid_argument("transport options: " + join_problems(problems));
  }
  if (o.profile == "localhost") {
    const std::vector<std::string> ifs = o.interfaces.empty() ? std::vector<std::string>{"127.0.0.1"} : o.interfaces;
    const std::vector<std::string> peers = o.initial_peers.empty() ? ifs : o.initial_peers;
    apply_udp(o, ifs, peers, qos);
  } else if (o.profile == "udp") {
    apply_udp(o, o.interfaces, o.initial_peers, qos);
  } else if (o.profile == "shm") {
    apply_shm(o, qos);
  } else if (o.profile == "xml") {
    skip_default_xml();
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    check(factory->load_XML_profiles_file(o.xml_file), "load_XML_profiles_file(" + o.xml_file + ")");
    check(factory->get_participant_qos_from_profile(o.xml_profile, qos),
          "get_participant_qos_from_profile(" + o.xml_profile + ")");
  }
}

void set_intraprocess_delivery(bool enabled) {
  eprosima::fastrtps::LibrarySettingsAttributes att;
  att.intraprocess_delivery = enabled ? eprosima::fastrtps::INTRAPROCESS_FULL : eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(att);
}

// ---- detail ----------------------------------------------------------------------------------

namespace detail {

const char* return_code_name(const ReturnCode& rc) {
  switch (rc()) {
    case ReturnCode::RETCODE_OK: return "OK";
    case ReturnCode::RETCODE_ERROR: return "ERROR";
    case ReturnCode::RETCODE_UNSUPPORTED: return "UNSUPPORTED";
    case ReturnCode::RETCODE_BAD_PARAMETER: return "BAD_PARAMETER";
    case ReturnCode::RETCODE_PRECONDITION_NOT_MET: return "PRECONDITION_NOT_MET";
    case ReturnCode::RETCODE_OUT_OF_RESOURCES: return "OUT_OF_RESOURCES";
    case ReturnCode::RETCODE_NOT_ENABLED: return "NOT_ENABLED";
    case ReturnCode::RETCODE_IMMUTABLE_POLICY: return "IMMUTABLE_POLICY";
    case ReturnCode::RETCODE_INCONSISTENT_POLICY: return "INCONSISTENT_POLICY";
    case ReturnCode::RETCODE_ALREADY_DELETED: return "ALREADY_DELETED";
    case ReturnCode::RETCODE_TIMEOUT: return "TIMEOUT";
    case ReturnCode::RETCODE_NO_DATA: return "NO_DATA";
    case ReturnCode::RETCODE_ILLEGAL_OPERATION: return "ILLEGAL_OPERATION";
    case ReturnCode::RETCODE_NOT_ALLOWED_BY_SECURITY: return "NOT_ALLOWED_BY_SECURITY";
    default: return "UNKNOWN";
  }
}

void check(const ReturnCode& rc, const std::string& call) {
  if (rc != ReturnCode::RETCODE_OK) {
    throw std::runtime_error("Fast DDS " + call + " failed: " + return_code_name(rc));
  }
}

namespace {
/// The generated type support of a topic's type (under its IDL name).
fdds::TopicDataType* new_type(Topic t) {
  switch (t) {
#define AQUAFEL_DDS_NEW_TYPE(e, ns, type, ...) \
  case Topic::k##e: return new ns::type##PubSubType();
    AQUAFEL_DDS_TOPICS(AQUAFEL_DDS_NEW_TYPE)
#undef AQUAFEL_DDS_NEW_TYPE
  }
  throw std::invalid_argument("new_type: unknown topic");
}

/// Content filters (DDS-SQL) need the TypeObjects in the factory, found by the topic's type
/// name; a generated type registers its own only when a sample is first constructed, so
/// register every file's types once up front (under their IDL names), then each topic's type
/// under its ROS 2 name too (the same TypeObject: the wire layout is the same, only the name
/// differs). In this order: making a TypeObject before its file registered crashes Fast DDS.
void register_type_objects() {
  static std::once_flag once;
  std::call_once(once, [] {
    aquafel_idl_register_types();
    auto* factory = eprosima::fastrtps::types::TypeObjectFactory::get_instance();
    auto add = [factory](const TopicSpec& spec, auto identifier, auto object) {
      for (bool complete : {true, false}) {
        const auto* id = identifier(complete);
        factory->add_type_object(spec.ros_type_name, id, object(complete));
      }
    };
#define AQUAFEL_DDS_REGISTER(e, ns, type, ...)                                                      \
  add(topic_spec(Topic::k##e), [](bool c) { return ns::Get##type##Identifier(c); },                 \
      [](bool c) { return ns::Get##type##Object(c); });
    AQUAFEL_DDS_TOPICS(AQUAFEL_DDS_REGISTER)
#undef AQUAFEL_DDS_REGISTER
  });
}
}  // namespace

namespace {
constexpr std::uint32_t kSecuredMessageSize = 8192;
constexpr std::chrono::milliseconds kRadioInitialAcknack{2000};  // see ParticipantCore::initial_acknack

// DDS Security: the builtin plugins with the identity's files (checked first: Fast DDS reports
// any problem with them only as a failed participant creation).
void apply_security(const SecurityOptions& o, fdds::DomainParticipantQos& qos) {
  const auto problems = check_security(o);
  if (!problems.empty()) {
    throw std::invalid_argument("DDS security: " + join_problems(problems));
  }
  auto& props = qos.properties().properties();
  auto set = [&props](const std::string& k, const std::string& v) { props.emplace_back(k, v); };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.", access = "dds.sec.access.builtin.Access-Permissions.";
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set(auth + "identity_ca", "file://" + o.identity_ca);
  set(auth + "identity_certificate", "file://" + o.certificate);
  set(auth + "private_key", "file://" + o.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set(access + "permissions_ca", "file://" + o.permissions_ca);
  set(access + "governance", "file://" + o.governance);
  set(access + "permissions", "file://" + o.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// Writers in the default partition, named: the partition "" (not an empty list). Readers in
// the default partition match both alike, and so does a reader in partition "*" (DDS matches a
// named partition by pattern, never an empty list): a ROS 2 node whose profile reads every
// partition (ros2/fastdds-localhost.xml) reads an unsecured fleet, a secured fleet's
// partitions and its open topics with one profile.
fdds::PublisherQos default_partition_writers() {
  fdds::PublisherQos q;
  q.partition().push_back("");
  return q;
}
}  // namespace

ParticipantCore::ParticipantCore(int domain_id, const std::string& participant_name,
                                 const TransportOptions& transport, const SecurityOptions& security)
    : domain(domain_id),
      name(participant_name),
      ros2_names(transport.ros2_names),
      secured(security.enabled),
      heartbeat(transport.heartbeat_ms),
      initial_acknack(transport.pace_kbps > 0 ? kRadioInitialAcknack : detail::kFastDdsInitialAcknack) {
  if (domain_id < 0 || domain_id > 232) {
    throw std::invalid_argument("DDS domain id must be in 0..232, got " + std::to_string(domain_id));
  }
  skip_default_xml();
  // Before any participant exists: Fast DDS threads read the TypeObject factory during discovery.
  register_type_objects();
  fdds::DomainParticipantQos qos;  // built from scratch: never from (XML) default profiles
  apply_transport(transport, qos);
  qos.name(participant_name);
  if (security.enabled) {
    apply_security(security, qos);
    // Fast DDS 2.9.1 sends the authentication handshake (certificate, signed permissions,
    // participant data: about 5 KB) unfragmented, in messages of the participant's largest
    // message size, so a secured participant's UDP datagrams must hold it (they are
    // IP-fragmented on the wire; data fragments grow to this size too).
    for (auto& t : qos.transport().user_transports)
      if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
        udp->maxMessageSize = std::max(udp->maxMessageSize, kSecuredMessageSize);
        // (and at least one message: an XML profile's transport keeps the 65500-byte default)
        udp->sendBufferSize = std::max({udp->sendBufferSize, 4 * kSecuredMessageSize, udp->maxMessageSize});
        udp->receiveBufferSize = std::max({udp->receiveBufferSize, 4 * kSecuredMessageSize, udp->maxMessageSize});
      }
  }
  if (transport.pace_kbps > 0)  // a radio link: the UDP transport under the pacing one
    for (auto& t : qos.transport().user_transports)
      if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
        auto radio_transport = std::make_shared<detail::RadioTransportDescriptor>(t, transport.pace_kbps);
        radio = radio_transport->counters;
        pace_kbps = transport.pace_kbps;
        t = radio_transport;
      }
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  // A secured participant that dropped a live peer (its announcements starved for a lease on a
  // loaded host) could not authenticate it again while the peer kept its session (Fast DDS 2.9.1:
  // "failed authentication" over and over, the pair never matched again): a long lease. The
  // roles detect lost peers by their own heartbeats (ProtocolConfig::lease_s), not by this.
  const auto lease = security.enabled ? kSecuredParticipantLease : kParticipantLease;
  discovery.leaseDuration = eprosima::fastrtps::Duration_t(
      std::max(static_cast<double>(lease.count()) / 1e3, kLeaseAnnouncements * transport.announcement_s));
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(transport.announcement_s);
  discovery.initial_announcements.count = static_cast<std::uint32_t>(transport.initial_announcements);
  discovery.initial_announcements.period = eprosima::fastrtps::Duration_t(transport.initial_announcement_s);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id), qos, &listener,
                                            fdds::StatusMask::none());
  if (participant == nullptr) {
    throw std::runtime_error("Fast DDS create_participant(domain " + std::to_string(domain_id) + ", '" +
                             participant_name + "', profile '" + transport.profile + "'" +
                             (security.enabled ? ", secured" : "") + ") failed");
  }
  fdds::PublisherQos pq = default_partition_writers();
  fdds::SubscriberQos sq;
  if (security.enabled) {
    // Each identity writes in its own partition (granted by its permissions); readers read all.
    if (!security.partition.empty()) {
      pq.partition().clear();
      pq.partition().push_back(security.partition.c_str());
    }
    for (const char* p : {"server", "zone.*", "vehicle.*"}) sq.partition().push_back(p);
  }
  publisher = participant->create_publisher(pq, nullptr);
  subscriber = publisher ? participant->create_subscriber(sq, nullptr) : nullptr;
  if (publisher == nullptr || subscriber == nullptr) {
    destroy();
    throw std::runtime_error(std::string("Fast DDS ") + (publisher ? "create_subscriber" : "create_publisher") +
                             " failed");
  }
}

ParticipantCore::~ParticipantCore() { destroy(); }

void ParticipantCore::destroy() noexcept {
  if (participant == nullptr) return;
  // Endpoints hold this core, so none is left: delete topics, publisher, subscriber, then it.
  ReturnCode rc = participant->delete_contained_entities();
  if (rc != ReturnCode::RETCODE_OK) {
    std::fprintf(stderr, "aquafel::dds: delete_contained_entities of '%s' failed: %s\n", name.c_str(),
                 return_code_name(rc));
  }
  rc = fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  if (rc != ReturnCode::RETCODE_OK) {
    std::fprintf(stderr, "aquafel::dds: delete_participant '%s' failed: %s\n", name.c_str(), return_code_name(rc));
  }
  participant = nullptr;
  publisher = nullptr;
  subscriber = nullptr;
  open_publisher = nullptr;
  open_subscriber = nullptr;
}


fdds::TypeSupport ParticipantCore::type(Topic t) {
  register_type_objects();
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = types_.find(t);
  if (it != types_.end()) return it->second;
  const TopicSpec& spec = topic_spec(t);
  fdds::TypeSupport ts(new_type(t));
  if (ts.get_type_name() != spec.type_name || ts->m_isGetKeyDefined != spec.keyed) {
    throw std::logic_error("topic table and generated code disagree: table says " + std::string(spec.type_name) +
                           (spec.keyed ? " (keyed)" : " (key-less)") + ", generated code says " + ts.get_type_name() +
                           (ts->m_isGetKeyDefined ? " (keyed)" : " (key-less)"));
  }
  // ROS 2 names: the same generated type under its ROS 2 name, key-less where ROS 2 reads it
  // (Exposure): ROS 2 matches type names (it sends no TypeInformation) and key-less readers.
  ts->setName(wire_type_name(spec, ros2_names).c_str());
  ts->m_isGetKeyDefined = wire_keyed(spec, ros2_names);
  // Endpoints are announced without their TypeObject and TypeInformation: types match by name
  // (every role has the same generated types; ROS 2 sends neither), and the content filters
  // read the TypeObjects from the local factory. With them, an endpoint's discovery data was
  // about 1 KB, and a vehicle's join sent about 40 KB of it each way: more than a 64 kbit/s
  // radio link's queue holds (docs/benchmarks.md, "64 kbit/s vehicle links").
  ts->auto_fill_type_object(false);
  ts->auto_fill_type_information(false);
  check(ts.register_type(participant), "register_type(" + ts.get_type_name() + ")");
  types_.emplace(t, ts);
  return ts;
}

fdds::Publisher* ParticipantCore::publisher_for(Topic t) {
  if (!secured || !open_partition(topic_spec(t))) return publisher;
  std::lock_guard<std::mutex> lock(mutex_);
  if (open_publisher == nullptr) {  // the default partition: a secured ROS 2 reader matches it
    open_publisher = participant->create_publisher(default_partition_writers(), nullptr);
    if (open_publisher == nullptr) throw std::runtime_error("Fast DDS create_publisher (default partition) failed");
  }
  return open_publisher;
}

fdds::Subscriber* ParticipantCore::subscriber_for(Topic t) {
  if (!secured || !open_partition(topic_spec(t))) return subscriber;
  std::lock_guard<std::mutex> lock(mutex_);
  if (open_subscriber == nullptr) {
    open_subscriber = participant->create_subscriber(fdds::SubscriberQos(), nullptr);
    if (open_subscriber == nullptr) throw std::runtime_error("Fast DDS create_subscriber (default partition) failed");
  }
  return open_subscriber;
}

fdds::Topic* ParticipantCore::topic(Topic t, const std::string& topic_name) {
  const TopicSpec& spec = topic_spec(t);
  const std::string n = wire_topic_name(topic_name.empty() ? spec.name : topic_name, ros2_names);
  fdds::TypeSupport ts = type(t);
  const std::string type_name = ts.get_type_name();
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = topics_.find(n);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type_name) {
      throw std::invalid_argument("topic '" + n + "' already has type " + it->second->get_type_name());
    }
    return it->second;
  }
  fdds::Topic* topic = participant->create_topic(n, type_name, fdds::TopicQos());
  if (topic == nullptr) throw std::runtime_error("Fast DDS create_topic(" + n + ") failed");
  topics_.emplace(n, topic);
  return topic;
}

fdds::ContentFilteredTopic* ParticipantCore::create_filtered(fdds::Topic* related, const std::string& expression,
                                                             const std::vector<std::string>& parameters) {
  std::string n;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    n = related->get_name() + "|filtered#" + std::to_string(++filtered_);
  }
  auto* cft = participant->create_contentfilteredtopic(n, related, expression, parameters);
  if (cft == nullptr) {
    throw std::invalid_argument("Fast DDS create_contentfilteredtopic(" + related->get_name() + ", \"" + expression +
                                "\") failed (bad expression or parameters?)");
  }
  return cft;
}

void ParticipantCore::delete_filtered(fdds::ContentFilteredTopic* cft) {
  if (cft == nullptr) return;
  ReturnCode rc = participant->delete_contentfilteredtopic(cft);
  if (rc != ReturnCode::RETCODE_OK) {
    std::fprintf(stderr, "aquafel::dds: delete_contentfilteredtopic failed: %s\n", return_code_name(rc));
  }
}

void ParticipantCore::Listener::on_participant_discovery(fdds::DomainParticipant*,
                                                         eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  std::ostringstream guid;
  guid << info.info.m_guid.guidPrefix;
  using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
  {
    std::lock_guard<std::mutex> lock(core->discovery_mutex);
    switch (info.status) {
      case S::DISCOVERED_PARTICIPANT: core->remote.insert(guid.str()); break;
      case S::REMOVED_PARTICIPANT: core->remote.erase(guid.str()); break;
      case S::DROPPED_PARTICIPANT:
        core->remote.erase(guid.str());
        if (core->secured)  // a secured peer must authenticate again to come back
          std::fprintf(stderr, "aquafel::dds: '%s': participant %s dropped (its lease expired)\n", core->name.c_str(),
                       guid.str().c_str());
        break;
      default: break;
    }
  }
  core->discovery_cv.notify_all();
}

void ParticipantCore::Listener::on_publisher_discovery(fdds::DomainParticipant*,
                                                       eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  if (!core->secured) return;
  std::ostringstream guid;
  guid << info.info.guid();
  using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
  {
    std::lock_guard<std::mutex> lock(core->discovery_mutex);
    if (info.status == S::REMOVED_WRITER) {
      core->writer_partition.erase(guid.str());
    } else {
      const auto names = info.info.m_qos.m_partition.names();
      core->writer_partition[guid.str()] = names.empty() ? std::string() : names.front();
    }
  }
  core->discovery_cv.notify_all();
}

#if HAVE_SECURITY
void ParticipantCore::Listener::onParticipantAuthentication(
    fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  std::ostringstream guid;
  guid << info.guid.guidPrefix;
  if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT)
    std::fprintf(stderr, "aquafel::dds: '%s': participant %s failed authentication (not of this fleet, or the handshake failed)\n",
                 core->name.c_str(), guid.str().c_str());
}
#endif

bool ParticipantCore::partition_of(const std::string& guid, std::string& out, std::chrono::milliseconds wait) {
  std::unique_lock<std::mutex> lock(discovery_mutex);
  const bool found =
      discovery_cv.wait_for(lock, wait, [&] { return writer_partition.count(guid) > 0; });
  if (found) out = writer_partition.at(guid);
  return found;
}

}  // namespace detail

// ---- Participant -----------------------------------------------------------------------------

Participant::Participant(int domain, const std::string& name, const TransportOptions& transport,
                         const SecurityOptions& security)
    : core_(std::make_shared<detail::ParticipantCore>(domain, name, transport, security)) {}

bool Participant::secured() const { return core_->secured; }

Participant::~Participant() = default;

void Participant::announce() {
  fdds::DomainParticipantQos qos;
  detail::check(core_->participant->get_qos(qos), "get_qos");
  auto data = qos.user_data().data_vec();
  data.resize(4, 0);
  for (int i = 0; i < 4 && ++data[i] == 0; ++i) {  // a 32-bit counter: a new value each time
  }
  qos.user_data().data_vec(data);
  detail::check(core_->participant->set_qos(qos), "set_qos(user_data)");
}

int Participant::domain() const { return core_->domain; }
const std::string& Participant::name() const { return core_->name; }
TrafficCounters& Participant::traffic() { return core_->traffic; }
TrafficReport Participant::traffic_report() const {
  TrafficReport r = core_->traffic.snapshot();
  if (core_->radio) {
    r.radio.pace_kbps = core_->pace_kbps;
    r.radio.sent_bytes = core_->radio->sent_bytes;
    r.radio.dropped_datagrams = core_->radio->dropped_datagrams;
    r.radio.handshakes_kept_back = core_->radio->handshakes_kept_back;
    r.radio.max_queued_bytes = core_->radio->max_queued_bytes;
  }
  return r;
}
fdds::DomainParticipant* Participant::native() const { return core_->participant; }

std::size_t Participant::discovered_participants() const {
  std::lock_guard<std::mutex> lock(core_->discovery_mutex);
  return core_->remote.size();
}

bool Participant::wait_for_participants(std::size_t n, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(core_->discovery_mutex);
  return core_->discovery_cv.wait_for(lock, timeout, [&] { return core_->remote.size() >= n; });
}

}  // namespace aquafel::dds
