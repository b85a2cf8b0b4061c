#pragma once
/// Conversions between the core's messages and the IDL wire types. The core never sees IDL
/// types; the DDS edges of the roles convert with these overloads.
///
/// from_idl() validates what a core object needs (sizes, offsets, enum values, names) and throws
/// std::invalid_argument naming the field for a malformed message: catch it at the edge and drop
/// the sample.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "aquafel/core/fusion.hpp"
#include "aquafel/core/messages.hpp"
#include "aquafel/core/mission.hpp"
#include "aquafel/core/protocol.hpp"
#include "aquafel/dds/idl.hpp"
#include "aquafel/dds/traffic.hpp"

namespace aquafel {
enum class Phase;  // aquafel/core/server.hpp
enum class Step;   // aquafel/core/server.hpp
}  // namespace aquafel

namespace aquafel::dds {

// ---- messages the core has no struct for -------------------------------------------------------

/// What the server announces about the mission (topic "aquafel/mission").
struct MissionInfo {
  std::string scenario;
  std::string digest;
  std::string map;
  int width = 0;
  int height = 0;
  int vehicles = 0;
  Planner planner = Planner::kAquafelFederated;
  Profile profile = Profile::kReference;
  Phase phase{};  ///< Phase::kExploration
  std::uint64_t seed = 0;
  bool lockstep = true;
  std::int64_t tick = 0;
};

/// The protocol's command and its kinds (aquafel/core/protocol.hpp) on topic "aquafel/command".
using aquafel::Command;
using aquafel::CommandKind;

/// A role's status (topic "aquafel/status").
struct RoleStatus {
  std::string role;
  int id = -1;
  std::int64_t tick = 0;
  std::vector<std::pair<std::string, std::int64_t>> counters;
  std::string text;
};
/// Appends the report's counters as "<topic>/{tx,rx}_{messages,bytes}".
void add_traffic_counters(const TrafficReport& report, RoleStatus& status);
/// The traffic counters of a status (inverse of add_traffic_counters; other counters ignored).
TrafficReport traffic_from_counters(const RoleStatus& status);

/// Zone-model encodings (aquafel/core/model_encoding.hpp).
using aquafel::ModelCoding;
using aquafel::ModelEncoding;

// ---- core <-> IDL ---------------------------------------------------------------------------

aquafel_idl::VehicleState to_idl(const VehicleState& s);
VehicleState from_idl(const aquafel_idl::VehicleState& s);

/// `learner` = who fits the sample: -1 the server, k zone node k (MissionServer::learner_of).
aquafel_idl::Sample to_idl(const Sample& s, int learner);
Sample from_idl(const aquafel_idl::Sample& s);

/// `tick` = tick of the sampling event the guidance follows (for lock-step ordering).
aquafel_idl::Guidance to_idl(const Guidance& g, std::int64_t tick = 0);
Guidance from_idl(const aquafel_idl::Guidance& g);

aquafel_idl::FitReport to_idl(const FitReport& r, std::int64_t tick = 0);
FitReport from_idl(const aquafel_idl::FitReport& r);

aquafel_idl::ZonePlan to_idl(const ZonePlan& p, std::int64_t tick = 0);
ZonePlan from_idl(const aquafel_idl::ZonePlan& p);

/// A zone model in `coding` (model_encoding.hpp has each encoding's loss). The codes a zone node
/// kept (ZoneModel::mean_code / std_code, same encoding) are written as they are, so the receiver
/// decodes exactly the values the node holds; without them the values are encoded here. Deflate
/// (zlib) is lossless. Throws std::invalid_argument for inconsistent sizes, a q8 grid with
/// NaN/inf, q8-delta of a model that is not relative, or a relative model in another encoding.
aquafel_idl::ModelGrid to_idl(const ZoneModel& m, ModelCoding coding, std::uint64_t version = 0,
                              std::int64_t tick = 0);
/// Float32 (default) halves the grid; values then carry ~7 significant digits (relative error
/// <= 2^-24, plus flush of |x| < 1.2e-38 to 0 and overflow to inf beyond 3.4e38).
aquafel_idl::ModelGrid to_idl(const ZoneModel& m, ModelEncoding encoding = ModelEncoding::kFloat32,
                              std::uint64_t version = 0, std::int64_t tick = 0);
/// The decoded model, its coding and codes; a Q8_DELTA grid gives a relative model (the server
/// adds the exploration model). Refuses wrong sizes, a bad deflate stream, an unknown encoding
/// and a non-finite or negative q8 scale.
ZoneModel from_idl(const aquafel_idl::ModelGrid& m);
ModelEncoding encoding_of(const aquafel_idl::ModelGrid& m);

aquafel_idl::Command to_idl(const Command& c);
Command from_idl(const aquafel_idl::Command& c);

aquafel_idl::RoleKind to_idl(RoleKind r);
RoleKind from_idl(aquafel_idl::RoleKind r);
aquafel_idl::Hello to_idl(const Hello& m);
Hello from_idl(const aquafel_idl::Hello& m);
aquafel_idl::Welcome to_idl(const Welcome& m);
Welcome from_idl(const aquafel_idl::Welcome& m);
aquafel_idl::Heartbeat to_idl(const Heartbeat& m);
Heartbeat from_idl(const aquafel_idl::Heartbeat& m);
aquafel_idl::Bye to_idl(const Bye& m);
Bye from_idl(const aquafel_idl::Bye& m);
aquafel_idl::SampleAck to_idl(const SampleAck& m);
SampleAck from_idl(const aquafel_idl::SampleAck& m);
aquafel_idl::ExplorationData to_idl(const ExplorationData& m);
ExplorationData from_idl(const aquafel_idl::ExplorationData& m);

aquafel_idl::Mission to_idl(const MissionInfo& m);
MissionInfo from_idl(const aquafel_idl::Mission& m);

aquafel_idl::Status to_idl(const RoleStatus& s);
RoleStatus from_idl(const aquafel_idl::Status& s);

// ---- helpers ---------------------------------------------------------------------------------

/// Run-length code of a list of indices: pairs (first, count) of consecutive increasing values.
std::vector<std::int32_t> encode_runs(const std::vector<int>& indices);
/// Inverse of encode_runs; throws std::invalid_argument on an odd length, a negative count or a
/// total different from `expected_count` (when >= 0).
std::vector<int> decode_runs(const std::vector<std::int32_t>& runs, long long expected_count = -1);

}  // namespace aquafel::dds
