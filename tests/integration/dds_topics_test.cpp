// The topic table (common/dds/topics.hpp) and the NavSatFix conversion: names, ROS 2 names,
// keys, writers, the fix of a position and NavSatFix's wire layout; ros2/aquafel_msgs against
// the IDL. No sockets (label "unit").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "aquafel/dds/fix.hpp"
#include "aquafel/dds/topics.hpp"
#include "aquafel/io/geo.hpp"
#include "aquafel_idl/navsatfixPubSubTypes.h"

namespace aquafel::dds {
namespace {

std::set<std::string> written_by(unsigned flag) {
  std::set<std::string> names;
  for (const auto& t : all_topics())
    if (t.writers & flag) names.insert(t.name);
  return names;
}

TEST(TopicTable, EveryEntryHasItsIdlAndRos2TypeNames) {
  for (const auto& t : all_topics()) {
    const std::string type = t.type_name, ros = t.ros_type_name;
    const std::string base = type.substr(type.rfind("::") + 2);
    EXPECT_EQ(ros.substr(ros.rfind("::") + 2), base + "_") << t.name;
    EXPECT_NE(ros.find("::msg::dds_::"), std::string::npos) << t.name;
    if (t.topic == Topic::kFix) {
      EXPECT_EQ(type, "sensor_msgs::msg::NavSatFix");
      EXPECT_EQ(ros, "sensor_msgs::msg::dds_::NavSatFix_");
    } else {
      EXPECT_EQ(type, "aquafel_idl::" + base) << t.name;
      EXPECT_EQ(ros, "aquafel_msgs::msg::dds_::" + base + "_") << t.name;
    }
    EXPECT_EQ(wire_type_name(t, false), type);
    EXPECT_EQ(wire_type_name(t, true), ros);
  }
  EXPECT_STREQ(topic_spec(Topic::kSample).ros_type_name, "aquafel_msgs::msg::dds_::Sample_");
}

TEST(TopicTable, Ros2NamesPrefixEveryTopicWithRt) {
  EXPECT_EQ(wire_topic_name("aquafel/sample", false), "aquafel/sample");
  EXPECT_EQ(wire_topic_name("aquafel/sample", true), "rt/aquafel/sample");
  EXPECT_EQ(wire_topic_name(topic_name(Topic::kFix), true, 3), "rt/aquafel/vehicle_3/fix");
  EXPECT_EQ(wire_topic_name(topic_name(Topic::kFix), false, 12), "aquafel/vehicle_12/fix");
  EXPECT_THROW(wire_topic_name(topic_name(Topic::kFix), true),
               std::invalid_argument);  // whose fix?
  Topic found{};
  ASSERT_TRUE(find_topic("rt/aquafel/sample", &found));
  EXPECT_EQ(found, Topic::kSample);
  ASSERT_TRUE(find_topic("rt/aquafel/vehicle_7/fix", &found));
  EXPECT_EQ(found, Topic::kFix);
  ASSERT_TRUE(find_topic("aquafel/vehicle_0/fix", &found));
  EXPECT_EQ(found, Topic::kFix);
  EXPECT_FALSE(find_topic("aquafel/vehicle_x/fix", nullptr));
  EXPECT_FALSE(find_topic("aquafel/vehicle_/fix", nullptr));
  EXPECT_FALSE(find_topic("rt/aquafel/nothing", nullptr));
}

TEST(TopicTable, Ros2NamesDropTheKeyOnlyWhereRos2Reads) {
  for (const auto& t : all_topics()) {
    EXPECT_EQ(wire_keyed(t, false), t.keyed) << t.name;  // default naming: as today
    EXPECT_EQ(wire_keyed(t, true), t.keyed && t.ros == Exposure::kKeyed) << t.name;
  }
  // Samples: one instance per writer, keep-all, so key-less changes nothing; ROS 2 echoes them.
  EXPECT_FALSE(wire_keyed(topic_spec(Topic::kSample), true));
  // Guidance keeps one sample per swarm in the server's one writer: it must keep its key.
  EXPECT_TRUE(wire_keyed(topic_spec(Topic::kGuidance), true));
  EXPECT_TRUE(open_partition(topic_spec(Topic::kFix)));
  EXPECT_FALSE(open_partition(topic_spec(Topic::kSample)));
}

TEST(TopicTable, WritersAreTheRolesThatWriteEachTopic) {
  // The permissions aquafel-pki grants (were hand-written lists before the table).
  const std::set<std::string> server = {
      "aquafel/mission",    "aquafel/command",   "aquafel/welcome",     "aquafel/guidance",
      "aquafel/fit_report", "aquafel/zone_plan", "aquafel/exploration", "aquafel/sample_ack",
      "aquafel/heartbeat",  "aquafel/bye",       "aquafel/status"};
  const std::set<std::string> node = {
      "aquafel/hello",      "aquafel/heartbeat",  "aquafel/bye",   "aquafel/guidance",
      "aquafel/fit_report", "aquafel/sample_ack", "aquafel/model", "aquafel/status"};
  const std::set<std::string> vehicle = {
      "aquafel/hello",  "aquafel/heartbeat", "aquafel/bye",    "aquafel/vehicle_state",
      "aquafel/sample", "aquafel/waypoint",  "aquafel/status", "aquafel/vehicle_{id}/fix"};
  EXPECT_EQ(written_by(writers::kS), server);
  EXPECT_EQ(written_by(writers::kN), node);
  EXPECT_EQ(written_by(writers::kV), vehicle);
}

// ---- NavSatFix -------------------------------------------------------------------------------

LakeMap georeferenced_map() {
  LakeMap map(10, 10, std::vector<std::uint8_t>(100, 1), 100.0, "square");
  // The grid's top-left corner 500 m west and north of (lon0, lat0): cell (5, 5) is the centre.
  map.set_georeference(io::georeference(-57.35, -25.30, -500.0, 500.0));
  return map;
}

TEST(NavSatFix, APositionBecomesItsLonLatOnTheMapsGeoreference) {
  const LakeMap map = georeferenced_map();
  const GeoFix centre = fix_of(map, {5.0, 5.0}, 1700000000.25, 3);
  ASSERT_TRUE(centre.valid);
  EXPECT_NEAR(centre.lat_deg, -25.30, 1e-9);
  EXPECT_NEAR(centre.lon_deg, -57.35, 1e-9);
  EXPECT_EQ(centre.frame_id, "aquafel/vehicle_3");
  // One cell (100 m) east and south: the projection's own answer for those metres.
  double lon = 0, lat = 0;
  io::local_projection(-57.35, -25.30)->to_lonlat({100.0, -100.0}, &lon, &lat);
  const GeoFix off = fix_of(map, {6.0, 6.0}, 0.0, 3);
  EXPECT_DOUBLE_EQ(off.lon_deg, lon);
  EXPECT_DOUBLE_EQ(off.lat_deg, lat);
  EXPECT_GT(off.lon_deg, centre.lon_deg);
  EXPECT_LT(off.lat_deg, centre.lat_deg);
}

TEST(NavSatFix, CarriesTheRos2FieldsOfAFix) {
  GeoFix f{true, -25.30, -57.35, 1700000000.75, "aquafel/vehicle_0"};
  const sensor_msgs::msg::NavSatFix m = to_idl(f);
  EXPECT_EQ(m.header().stamp().sec(), 1700000000);
  EXPECT_EQ(m.header().stamp().nanosec(), 750000000u);
  EXPECT_EQ(m.header().frame_id(), "aquafel/vehicle_0");
  EXPECT_EQ(m.status().status(), 0);  // STATUS_FIX
  EXPECT_EQ(m.latitude(), -25.30);
  EXPECT_EQ(m.longitude(), -57.35);
  EXPECT_TRUE(std::isnan(m.altitude()));
  EXPECT_EQ(m.position_covariance_type(), 0);  // COVARIANCE_TYPE_UNKNOWN
  for (double c : m.position_covariance()) EXPECT_EQ(c, 0.0);
  const GeoFix back = from_idl(m);
  EXPECT_TRUE(back.valid);
  EXPECT_EQ(back.lat_deg, f.lat_deg);
  EXPECT_NEAR(back.unix_s, f.unix_s, 1e-6);
  // A nanosecond part that rounds up to a whole second carries into the seconds.
  const auto carry = to_idl(GeoFix{true, 0, 0, 9.9999999999, ""});
  EXPECT_EQ(carry.header().stamp().sec(), 10);
  EXPECT_EQ(carry.header().stamp().nanosec(), 0u);
}

TEST(NavSatFix, AMapWithoutGeoreferenceGivesNoFix) {
  const LakeMap plain(4, 4, std::vector<std::uint8_t>(16, 1), 100.0, "plain");
  const GeoFix f = fix_of(plain, {1.0, 1.0}, 5.0, 1);
  EXPECT_FALSE(f.valid);
  const auto m = to_idl(f);
  EXPECT_EQ(m.status().status(), -1);  // STATUS_NO_FIX
  EXPECT_TRUE(std::isnan(m.latitude()));
  EXPECT_TRUE(std::isnan(m.longitude()));
  EXPECT_FALSE(from_idl(m).valid);
}

template <class T>
T at(const std::vector<unsigned char>& b, std::size_t offset) {
  T v;
  std::memcpy(&v, b.data() + 4 + offset, sizeof v);  // + 4: the encapsulation header
  return v;
}

TEST(NavSatFix, SerializesWithRos2sLayout) {
  // CDR is positional: ROS 2's sensor_msgs/NavSatFix (rmw_fastrtps, little-endian CDR) puts
  // every field at these offsets (Header: Time{int32, uint32}, string; NavSatStatus{int8,
  // uint16}; 3 float64; float64[9]; uint8), each aligned to its own size.
  GeoFix f{true, -25.5, -57.25, 100.5, "gps"};
  sensor_msgs::msg::NavSatFix m = to_idl(f);
  m.position_covariance()[8] = 2.5;
  m.position_covariance_type(2);
  m.status().service(1);
  sensor_msgs::msg::NavSatFixPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  ASSERT_TRUE(type.serialize(&m, &payload));
  std::vector<unsigned char> b(payload.data, payload.data + payload.length);
  ASSERT_EQ(b.size(), 4u + 121u);
  EXPECT_EQ(b[1], 1u);                             // CDR_LE
  EXPECT_EQ(at<std::int32_t>(b, 0), 100);          // stamp.sec
  EXPECT_EQ(at<std::uint32_t>(b, 4), 500000000u);  // stamp.nanosec
  EXPECT_EQ(at<std::uint32_t>(b, 8), 4u);          // frame_id length with its NUL
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data() + 4 + 12)), "gps");
  EXPECT_EQ(at<std::int8_t>(b, 16), 0);        // status.status
  EXPECT_EQ(at<std::uint16_t>(b, 18), 1u);     // status.service
  EXPECT_EQ(at<double>(b, 24), -25.5);         // latitude
  EXPECT_EQ(at<double>(b, 32), -57.25);        // longitude
  EXPECT_TRUE(std::isnan(at<double>(b, 40)));  // altitude
  EXPECT_EQ(at<double>(b, 48 + 8 * 8), 2.5);   // position_covariance[8]
  EXPECT_EQ(at<std::uint8_t>(b, 120), 2u);     // position_covariance_type
}

// ---- ros2/aquafel_msgs ------------------------------------------------------------------------

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The fields (ROS 2 type, name) of struct `name` in an IDL file, in order, IDL types mapped to
/// ROS 2's (an enum is 4 bytes on the wire: uint32).
std::vector<std::pair<std::string, std::string>> idl_fields(const std::string& idl,
                                                            const std::string& name) {
  static const std::map<std::string, std::string> ros = {
      {"long", "int32"},      {"unsigned long", "uint32"},
      {"long long", "int64"}, {"unsigned long long", "uint64"},
      {"double", "float64"},  {"boolean", "bool"},
      {"string", "string"},   {"octet", "uint8"},
      {"Phase", "uint32"},    {"CommandKind", "uint32"}};
  const std::string text = read_text(idl);
  const auto begin = text.find("struct " + name + "\n");
  EXPECT_NE(begin, std::string::npos) << name;
  const std::string body = text.substr(begin, text.find("};", begin) - begin);
  std::vector<std::pair<std::string, std::string>> out;
  const std::regex field(R"(^\s*(?:@key\s+)?(sequence<)?([a-zA-Z ]+?)(?:,\s*(\d+))?>?\s+(\w+);)");
  std::istringstream lines(body);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, field)) continue;
    EXPECT_TRUE(ros.count(m[2])) << "no ROS 2 type for IDL '" << m[2] << "' in " << name;
    // sequence<T> is T[], a bounded sequence<T, N> is T[<=N].
    const std::string seq = !m[1].matched ? "" : m[3].matched ? "[<=" + m[3].str() + "]" : "[]";
    out.emplace_back(ros.count(m[2]) ? ros.at(m[2]) + seq : "?", m[4]);
  }
  return out;
}

/// The fields of a .msg file (constants and comments skipped).
std::vector<std::pair<std::string, std::string>> msg_fields(const std::string& path) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream lines(read_text(path));
  for (std::string line; std::getline(lines, line);) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string type, name;
    if (!(words >> type >> name) || name.find('=') != std::string::npos) continue;
    out.emplace_back(type, name);
  }
  return out;
}

TEST(Ros2Messages, EveryEchoableTopicHasItsMsgFieldForField) {
  const std::string src = AQUAFEL_SOURCE_DIR;
  const std::map<std::string, std::string> idl_of = {
      {"Sample", "vehicle"}, {"Mission", "mission"}, {"Command", "mission"}, {"ZonePlan", "zones"}};
  for (const auto& t : all_topics()) {
    if (t.ros == Exposure::kKeyed || t.topic == Topic::kFix) continue;  // NavSatFix is ROS 2's own
    const std::string type = std::string(t.type_name).substr(std::string("aquafel_idl::").size());
    ASSERT_TRUE(idl_of.count(type))
        << "an echoable topic without ros2/aquafel_msgs/msg/" << type << ".msg";
    const auto idl = idl_fields(src + "/idl/" + idl_of.at(type) + ".idl", type);
    EXPECT_FALSE(idl.empty()) << type;
    EXPECT_EQ(msg_fields(src + "/ros2/aquafel_msgs/msg/" + type + ".msg"), idl) << type;
  }
}

/// The members of struct `name` in an IDL file, in order, as "[@key ]type name": a nested
/// struct by its own name (aquafel_msgs::msg::Point is Point) and an enum as the 4 bytes it is
/// on the wire (unsigned long: rosidl has no enums).
std::vector<std::string> idl_members(const std::string& path, const std::string& name) {
  static const std::set<std::string> enums = {"Phase", "CommandKind", "RoleKind", "ModelEncoding"};
  const std::string text = read_text(path);
  const std::regex head("struct " + name + R"(\s*\{)");
  std::smatch at;
  EXPECT_TRUE(std::regex_search(text, at, head)) << name << " in " << path;
  if (at.empty()) return {};
  const auto begin = static_cast<std::size_t>(at.position(0) + at.length(0));
  const std::string body = text.substr(begin, text.find("};", begin) - begin);
  std::vector<std::string> out;
  const std::regex member(R"(^\s*(@key\s+)?(sequence<)?([\w: ]+?)(,\s*\d+)?>?\s+(\w+);)");
  std::istringstream lines(body);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, member)) continue;
    std::string type = m[3];
    if (type.rfind("aquafel_msgs::msg::", 0) == 0) type = type.substr(std::string("aquafel_msgs::msg::").size());
    if (enums.count(type)) type = "unsigned long";
    if (m[2].matched) type = "sequence<" + type + m[4].str() + ">";
    out.push_back((m[1].matched ? "@key " : "") + type + " " + m[5].str());
  }
  return out;
}

TEST(Ros2Messages, EveryKeyedTopicHasItsKeyedIdlFieldForField) {
  // The keyed topics' messages (and the structs they nest) in ros2/aquafel_msgs/msg/*.idl: the
  // same members, types and keys as the fleet's IDL, so a keyed ROS 2 reader matches the
  // fleet's writers and computes the same instances.
  const std::string src = AQUAFEL_SOURCE_DIR;
  const std::map<std::string, std::string> idl_of = {
      {"VehicleState", "vehicle"}, {"Waypoint", "vehicle"}, {"Guidance", "guidance"}, {"FitReport", "guidance"},
      {"Point", "guidance"},       {"ModelGrid", "model"},  {"ModelLayerGrid", "model"},  {"Status", "status"},     {"Counter", "status"},
      {"Hello", "session"},        {"Welcome", "session"},  {"Heartbeat", "session"}, {"Bye", "session"},
      {"SampleAck", "session"},    {"ExplorationData", "session"}};
  std::set<std::string> keyed;
  for (const auto& t : all_topics()) {
    if (t.ros != Exposure::kKeyed) continue;
    const std::string type = std::string(t.type_name).substr(std::string("aquafel_idl::").size());
    keyed.insert(type);
    ASSERT_TRUE(idl_of.count(type)) << "a keyed topic without ros2/aquafel_msgs/msg/" << type << ".idl";
  }
  for (const auto& [type, file] : idl_of) {
    const auto fleet = idl_members(src + "/idl/" + file + ".idl", type);
    const auto ros = idl_members(src + "/ros2/aquafel_msgs/msg/" + type + ".idl", type);
    EXPECT_FALSE(fleet.empty()) << type;
    EXPECT_EQ(ros, fleet) << type;
    if (keyed.count(type)) {
      EXPECT_TRUE(std::any_of(ros.begin(), ros.end(), [](const std::string& m) { return m.rfind("@key ", 0) == 0; }))
          << type << " is keyed on the wire";
    }
  }
  // And each is listed in the package's CMakeLists.txt.
  const std::string cmake = read_text(src + "/ros2/aquafel_msgs/CMakeLists.txt");
  for (const auto& [type, file] : idl_of) EXPECT_NE(cmake.find("msg/" + type + ".idl"), std::string::npos) << type;
}

}  // namespace
}  // namespace aquafel::dds
