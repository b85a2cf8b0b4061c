// aquafel-intruder (test tool): joins a mission's DDS domain as an attacker would, listens to
// what the fleet says and forges a vehicle's hello, state and samples. Prints what it heard and
// how many of its writers' readers matched, as JSON.
//   aquafel-intruder --scenario S --domain D --seconds T [--until-file F] [--pki DIR --identity ID]
//                    [--as-vehicle N] [--value V] [--out FILE]
// Without --pki it has no certificates (plain DDS); with --pki it uses that identity.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"
#include "aquafel/io/scenario.hpp"

namespace idl = aquafel_idl;
using namespace aquafel;

int main(int argc, char** argv) {
  std::string scenario, pki, identity, until, out;
  int domain = -1, as_vehicle = 0;
  double seconds = 30, value = 1000.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--scenario") scenario = v;
    else if (a == "--domain") domain = std::atoi(v.c_str());
    else if (a == "--seconds") seconds = std::atof(v.c_str());
    else if (a == "--until-file") until = v;
    else if (a == "--pki") pki = v;
    else if (a == "--identity") identity = v;
    else if (a == "--as-vehicle") as_vehicle = std::atoi(v.c_str());
    else if (a == "--value") value = std::atof(v.c_str());
    else if (a == "--out") out = v;
    else {
      std::fprintf(stderr, "aquafel-intruder: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    const io::Scenario sc = io::load_scenario(scenario);
    const LakeMap map = io::scenario_map(sc);
    dds::SecurityOptions sec;
    if (!pki.empty()) {
      std::string tag = identity;
      if (auto s = tag.find('/'); s != std::string::npos) tag[s] = '-';
      sec = dds::pki_identity(pki, tag);
    }
    dds::Participant p(domain, "intruder", dds::TransportOptions{}, sec);
    dds::Reader<idl::Mission> mission(p);
    dds::Reader<idl::Command> command(p);
    dds::Reader<idl::Guidance> guidance(p);
    dds::Reader<idl::ZonePlan> plan(p);
    dds::Reader<idl::Welcome> welcome(p);
    dds::Writer<idl::Hello> hello(p);
    dds::Writer<idl::VehicleState> state(p);
    dds::Writer<idl::Sample> sample(p);
    const Cell c = map.water_cells()[map.num_water() / 2];
    const std::uint32_t boot = std::random_device{}() | 1u;
    long written = 0;
    std::size_t matched = 0;
    std::vector<idl::Mission> m1;
    std::vector<idl::Command> m2;
    std::vector<idl::Guidance> m3;
    std::vector<idl::ZonePlan> m4;
    std::vector<idl::Welcome> m5;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t seq = 0;; ++seq) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (t > seconds || (!until.empty() && std::filesystem::exists(until))) break;
      hello.write(dds::to_idl(Hello{{RoleKind::kVehicle, as_vehicle}, boot}));
      VehicleState st;
      st.vehicle = as_vehicle;
      st.tick = static_cast<std::int64_t>(seq);
      st.position = {double(c.x), double(c.y)};
      st.reading = value;
      state.write(dds::to_idl(st));
      Sample s;
      s.vehicle = as_vehicle;
      s.boot = boot;
      s.seq = seq;
      s.tick = static_cast<std::int64_t>(seq);
      s.position = {double(c.x), double(c.y)};
      s.value = value;
      for (int learner = -1; learner < sc.mission.vehicles; ++learner)
        if (sample.write(dds::to_idl(s, learner))) ++written;
      matched = std::max({matched, hello.matched(), state.matched(), sample.matched()});
      mission.take(m1);
      command.take(m2);
      guidance.take(m3);
      plan.take(m4);
      welcome.take(m5);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "{\"matched_readers\": %zu, \"written\": %ld, \"received\": {\"mission\": %zu, \"command\": %zu, "
                  "\"guidance\": %zu, \"zone_plan\": %zu, \"welcome\": %zu}}\n",
                  matched, written, m1.size(), m2.size(), m3.size(), m4.size(), m5.size());
    std::fputs(buf, stdout);
    if (!out.empty()) std::ofstream(out) << buf;
    std::fflush(stdout);
    std::_Exit(0);  // no DDS teardown (as the roles: Fast DDS 2.9.1 may abort in it)
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquafel-intruder: %s\n", e.what());
    return 1;
  }
}
