#include "aquafel/dds/bus.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <deque>
#include <initializer_list>
#include <optional>
#include <stdexcept>

#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"
#include "aquafel/dds/fix.hpp"

namespace aquafel::dds {
namespace idl = aquafel_idl;

namespace {
// The identity a writer's partition stands for (see SecurityOptions::partition).
Origin origin_of(const WriterFacts& w) {
  if (!w.secured) return Origin{};
  Origin o{Origin::Kind::kUnknown, {}};
  if (!w.known) return o;
  auto number = [](const std::string& s, int& out) {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) return false;
    out = std::stoi(s);
    return true;
  };
  int id = 0;
  if (w.partition == "server") o = Origin{Origin::Kind::kKnown, {RoleKind::kServer, 0}};
  else if (w.partition.rfind("zone.", 0) == 0 && number(w.partition.substr(5), id))
    o = Origin{Origin::Kind::kKnown, {RoleKind::kNode, id}};
  else if (w.partition.rfind("vehicle.", 0) == 0 && number(w.partition.substr(8), id))
    o = Origin{Origin::Kind::kKnown, {RoleKind::kVehicle, id}};
  return o;
}
}  // namespace

struct DdsPort::Impl {
  const Participant* participant;
  Address self;
  PortOptions options;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  /// Unix time at t0: the port's clock is monotonic but reads as Unix seconds, so the times a
  /// role records (faults) compare across processes and restarts.
  double unix0 = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<std::pair<Message, Origin>> queue;
  std::atomic<long> malformed{0}, refused{0};
  /// Re-announcements due (port clock): zone nodes start with the plan, after us (see
  /// Participant::announce); the role's own thread makes them, in receive().
  std::deque<double> announce_at;
  std::int64_t announced_plan = -1;  ///< the plan (tick) they were scheduled for
  // Writers of what this role sends (null = it never sends that).
  std::unique_ptr<Writer<idl::Command>> command;
  std::unique_ptr<Writer<idl::Hello>> hello;
  std::unique_ptr<Writer<idl::Welcome>> welcome;
  std::unique_ptr<Writer<idl::Heartbeat>> heartbeat;
  std::unique_ptr<Writer<idl::Bye>> bye;
  std::unique_ptr<Writer<idl::VehicleState>> state;
  std::unique_ptr<Writer<idl::Sample>> sample;
  std::unique_ptr<Writer<idl::SampleAck>> ack;
  std::unique_ptr<Writer<idl::Guidance>> guidance;
  std::unique_ptr<Writer<idl::FitReport>> report;
  std::unique_ptr<Writer<idl::ZonePlan>> plan;
  std::unique_ptr<Writer<idl::ExplorationData>> exploration;
  std::unique_ptr<Writer<idl::ModelGrid>> model;
  std::unique_ptr<Writer<sensor_msgs::msg::NavSatFix>> fix;  ///< vehicles with options.fix_map
  std::vector<std::unique_ptr<detail::ReaderCore>> readers;

  /// A new plan (sent or received): its zone nodes are starting now (aquafel-run starts them
  /// with the plan, node k k join intervals after it). A secured newcomer can authenticate with
  /// us only once it has heard our announcement (Fast DDS 2.9 answers a newcomer's only after
  /// authentication), so the server (for every zone's node) and a vehicle (for its zone's)
  /// announce themselves while the nodes come up. Caller holds `mutex`.
  void plan_seen(const PlanMsg& p, double now) {
    if (!options.announce_on_plan || !participant->secured() || p.tick == announced_plan) return;
    announced_plan = p.tick;
    std::vector<int> due{0};  // the nodes all at once
    if (options.join_interval_s > 0) {
      due.clear();
      const auto& a = p.plan.assignment;
      if (self.role != RoleKind::kVehicle)
        for (int k = 0; k < p.plan.zones.size(); ++k) due.push_back(k);
      else if (self.id >= 0 && self.id < int(a.size()) && a[std::size_t(self.id)] >= 0)
        due.push_back(a[std::size_t(self.id)]);  // a spare has no zone node to meet
    }
    announce_for(due, now, {1.0, 2.0, 4.0, 8.0, 16.0});
  }

  /// Re-announcements for the peers of turns `due` (joining `join_interval_s` apart from `now`),
  /// each `after` seconds into its turn, merged with those still due (a plan before the whole
  /// fleet joined): one announcement serves every peer due within a second. Caller holds
  /// `mutex` (or the port is not running yet).
  void announce_for(const std::vector<int>& due, double now, std::initializer_list<double> after) {
    std::vector<double> at;
    for (double t : announce_at)
      if (t > now) at.push_back(t);
    for (int k : due)
      for (double a : after) at.push_back(now + k * options.join_interval_s + a);
    std::sort(at.begin(), at.end());
    announce_at.clear();
    for (double t : at)
      if (announce_at.empty() || t - announce_at.back() >= 1.0) announce_at.push_back(t);
    cv.notify_one();
  }

  /// The port's clock (DdsPort::now).
  double clock() const { return unix0 + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }

  void push(Message&& m, const Origin& o) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      queue.emplace_back(std::move(m), o);
    }
    cv.notify_one();
  }

  /// A reader whose samples are converted to the core's message and queued.
  template <class Idl, class Convert>
  void read(Convert convert, const ReaderOptions& ro = {}) {
    readers.push_back(std::make_unique<detail::ReaderCore>(
        *participant, TopicOf<Idl>::value, ro, [this, convert](void* p, const WriterFacts& w) {
          try {
            push(Message(convert(*static_cast<const Idl*>(p))), origin_of(w));
          } catch (const std::exception&) {
            ++malformed;
          }
        }));
  }

  /// The sample with its synthetic record of options.sample_payload_bytes: a fixed pseudo-random
  /// pattern of the sample's identity (not compressible, the same on a resend).
  idl::Sample with_payload(idl::Sample s) const {
    if (options.sample_payload_bytes == 0) return s;
    std::vector<std::uint8_t> bytes(options.sample_payload_bytes);
    std::uint64_t x = (s.seq() + 1) * 0x9E3779B97F4A7C15ull ^ (std::uint64_t(std::uint32_t(s.vehicle())) << 32);
    for (auto& b : bytes) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      b = static_cast<std::uint8_t>(x);
    }
    s.payload(std::move(bytes));
    return s;
  }

  template <class Idl>
  void write(std::unique_ptr<Writer<Idl>>& w, const Idl& m) {
    if (!w) {
      ++refused;  // this role has no writer for it: a protocol bug, counted
      return;
    }
    if (!w->write(m)) ++refused;
  }
};

DdsPort::DdsPort(const Participant& participant, const Address& self, PortOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.participant = &participant;
  m.self = self;
  if (options.sample_payload_bytes > kMaxSamplePayload)
    throw std::invalid_argument("sample payload of " + std::to_string(options.sample_payload_bytes) +
                                " bytes: at most " + std::to_string(kMaxSamplePayload));
  m.options = options;
  // A fleet that joins one at a time: vehicle k makes its participant k join intervals after
  // the start, and a secured newcomer is answered only once it has heard our announcement (see
  // plan_seen), so the server announces itself when each one is due.
  if (self.role == RoleKind::kServer && options.join_interval_s > 0 && participant.secured()) {
    std::vector<int> due;
    for (int k = 1; k < options.fleet; ++k) due.push_back(k);
    m.announce_for(due, m.clock(), {1.0, 2.0, 4.0, 8.0});
  }
  const Participant& p = participant;
  auto hello = [](const idl::Hello& x) { return from_idl(x); };
  auto heartbeat = [](const idl::Heartbeat& x) { return from_idl(x); };
  auto bye = [](const idl::Bye& x) { return from_idl(x); };
  auto welcome = [](const idl::Welcome& x) { return from_idl(x); };
  auto command = [](const idl::Command& x) { return from_idl(x); };
  auto state = [](const idl::VehicleState& x) { return from_idl(x); };
  auto sample = [](const idl::Sample& x) { return SampleMsg{x.learner(), from_idl(x)}; };
  auto ack = [](const idl::SampleAck& x) { return from_idl(x); };
  auto guidance = [](const idl::Guidance& x) { return GuidanceMsg{x.tick(), from_idl(x), x.learner(), x.boot(), x.interim()}; };
  auto report = [](const idl::FitReport& x) { return FitReportMsg{x.tick(), from_idl(x)}; };
  auto plan = [](const idl::ZonePlan& x) { return PlanMsg{x.tick(), from_idl(x)}; };
  auto exploration = [](const idl::ExplorationData& x) { return from_idl(x); };
  auto model = [](const idl::ModelGrid& x) { return ZoneModelMsg{x.tick(), from_idl(x), x.learned(), x.refused()}; };
  const std::string id = std::to_string(self.id);
  switch (self.role) {
    case RoleKind::kServer:
      m.command = std::make_unique<Writer<idl::Command>>(p);
      m.welcome = std::make_unique<Writer<idl::Welcome>>(p);
      m.guidance = std::make_unique<Writer<idl::Guidance>>(p);
      m.report = std::make_unique<Writer<idl::FitReport>>(p);
      m.plan = std::make_unique<Writer<idl::ZonePlan>>(p);
      m.exploration = std::make_unique<Writer<idl::ExplorationData>>(p);
      m.ack = std::make_unique<Writer<idl::SampleAck>>(p);
      m.read<idl::Hello>(hello);
      m.read<idl::Heartbeat>(heartbeat);
      m.read<idl::Bye>(bye);
      m.read<idl::VehicleState>(state);
      m.read<idl::Sample>(sample, ReaderOptions{"", "learner = %0", {"-1"}});
      m.read<idl::FitReport>(report);
      m.read<idl::ModelGrid>(model);
      break;
    case RoleKind::kNode:
      m.hello = std::make_unique<Writer<idl::Hello>>(p);
      m.guidance = std::make_unique<Writer<idl::Guidance>>(p);
      m.report = std::make_unique<Writer<idl::FitReport>>(p);
      m.ack = std::make_unique<Writer<idl::SampleAck>>(p);
      m.model = std::make_unique<Writer<idl::ModelGrid>>(p);
      // Zone nodes and vehicles follow the server's liveliness only (ServerLink): the writers
      // filter the other roles' heartbeats out, so none crosses their links.
      m.read<idl::Heartbeat>(heartbeat, ReaderOptions{"", "role = 'ROLE_SERVER'", {}});
      m.read<idl::Welcome>(welcome, ReaderOptions{"", "to_role = 'ROLE_NODE' AND to_id = %0", {id}});
      m.read<idl::Command>(command);
      m.read<idl::VehicleState>(state);
      m.read<idl::Sample>(sample, ReaderOptions{"", "learner = %0", {id}});
      m.read<idl::ZonePlan>(plan);
      // No content filter here: Fast DDS 2.9 cannot send a filtered sample in fragments.
      m.read<idl::ExplorationData>(exploration);
      break;
    case RoleKind::kVehicle:
      m.hello = std::make_unique<Writer<idl::Hello>>(p);
      m.state = std::make_unique<Writer<idl::VehicleState>>(p);
      m.sample = std::make_unique<Writer<idl::Sample>>(p);
      m.read<idl::Heartbeat>(heartbeat, ReaderOptions{"", "role = 'ROLE_SERVER'", {}});
      m.read<idl::Welcome>(welcome, ReaderOptions{"", "to_role = 'ROLE_VEHICLE' AND to_id = %0", {id}});
      m.read<idl::Hello>(hello, ReaderOptions{"", "role = 'ROLE_NODE'", {}});  // a learner's restart
      m.read<idl::Command>(command);
      m.read<idl::ZonePlan>(plan);
      m.read<idl::Guidance>(guidance);
      m.read<idl::SampleAck>(ack, ReaderOptions{"", "vehicle = %0", {id}});
      m.read<idl::FitReport>(report);
      if (options.fix_map)
        m.fix = std::make_unique<Writer<sensor_msgs::msg::NavSatFix>>(
            p, WriterOptions{wire_topic_name(topic_name(Topic::kFix), false, self.id)});
      break;
  }
  m.heartbeat = std::make_unique<Writer<idl::Heartbeat>>(p);
  m.bye = std::make_unique<Writer<idl::Bye>>(p);
}

DdsPort::~DdsPort() = default;

double DdsPort::now() { return impl_->clock(); }

long DdsPort::malformed() const { return impl_->malformed; }
long DdsPort::refused() const { return impl_->refused; }

void DdsPort::publish(const Message& msg) {
  if (drop_outgoing && drop_outgoing(msg)) return;
  Impl& m = *impl_;
  std::visit(
      [&m](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Command>) m.write(m.command, to_idl(x));
        else if constexpr (std::is_same_v<T, Hello>) m.write(m.hello, to_idl(x));
        else if constexpr (std::is_same_v<T, Welcome>) m.write(m.welcome, to_idl(x));
        else if constexpr (std::is_same_v<T, Heartbeat>) m.write(m.heartbeat, to_idl(x));
        else if constexpr (std::is_same_v<T, Bye>) m.write(m.bye, to_idl(x));
        else if constexpr (std::is_same_v<T, VehicleState>) {
          m.write(m.state, to_idl(x));
          if (m.fix) m.write(m.fix, to_idl(fix_of(*m.options.fix_map, x.position, m.clock(), x.vehicle)));
        }
        else if constexpr (std::is_same_v<T, SampleMsg>) m.write(m.sample, m.with_payload(to_idl(x.sample, x.learner)));
        else if constexpr (std::is_same_v<T, SampleAck>) m.write(m.ack, to_idl(x));
        else if constexpr (std::is_same_v<T, GuidanceMsg>) {
          idl::Guidance g = to_idl(x.guidance, x.tick);
          g.learner(x.learner);
          g.boot(x.boot);
          g.interim(x.interim);
          m.write(m.guidance, g);
        }
        else if constexpr (std::is_same_v<T, FitReportMsg>) m.write(m.report, to_idl(x.report, x.tick));
        else if constexpr (std::is_same_v<T, PlanMsg>) {
          m.write(m.plan, to_idl(x.plan, x.tick));
          std::lock_guard<std::mutex> lock(m.mutex);
          m.plan_seen(x, m.clock());
        }
        else if constexpr (std::is_same_v<T, ExplorationData>) m.write(m.exploration, to_idl(x));
        else if constexpr (std::is_same_v<T, ZoneModelMsg>) {
          auto grid = to_idl(x.model, x.model.coding, 1, x.tick);  // the coding the zone node applied
          grid.learned(x.learned);
          grid.refused(x.refused);
          m.write(m.model, grid);
        }
      },
      msg);
}

bool DdsPort::receive(double deadline, Message& out) {
  Origin ignored;
  return receive(deadline, out, ignored);
}

bool DdsPort::receive(double deadline, Message& out, Origin& origin) {
  Impl& m = *impl_;
  std::unique_lock<std::mutex> lock(m.mutex);
  for (;;) {
    const double t = now();
    if (!m.announce_at.empty() && t >= m.announce_at.front()) {
      m.announce_at.pop_front();
      lock.unlock();
      try {
        const_cast<Participant*>(m.participant)->announce();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "aquafel::dds: re-announcement failed: %s\n", e.what());
      }
      lock.lock();
      continue;
    }
    const double until = m.announce_at.empty() ? deadline : std::min(deadline, m.announce_at.front());
    if (m.queue.empty() && until > t)
      m.cv.wait_for(lock, std::chrono::duration<double>(std::min(until - t, 3600.0)), [&m] { return !m.queue.empty(); });
    if (!m.queue.empty()) break;
    if (now() >= deadline) return false;
  }
  out = std::move(m.queue.front().first);
  origin = m.queue.front().second;
  m.queue.pop_front();
  if (const auto* p = std::get_if<PlanMsg>(&out)) m.plan_seen(*p, now());
  return true;
}

}  // namespace aquafel::dds
