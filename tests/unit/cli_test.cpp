// The executables' command lines (CLI11): typed, range-checked values, exit 2 naming the option
// on bad usage, exit 0 with the generated help, and the old option names still accepted.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "aquafel/app/role_options.hpp"
#include "experiment/options.hpp"
#include "run/options.hpp"

namespace {
using namespace aquafel;

/// argv of a command line ("prog" first).
struct Argv {
  explicit Argv(std::vector<std::string> a) : args(std::move(a)) {
    args.insert(args.begin(), "prog");
    for (const auto& s : args) ptrs.push_back(s.c_str());
  }
  int argc() const { return int(ptrs.size()); }
  const char* const* argv() const { return ptrs.data(); }
  std::vector<std::string> args;
  std::vector<const char*> ptrs;
};

struct Parsed {
  cli::Outcome outcome;
  std::string out, err;
  app::RoleOptions options;
};

Parsed role(app::RoleProgram p, std::vector<std::string> args) {
  Argv a(std::move(args));
  Parsed r;
  std::ostringstream out, err;
  r.outcome = app::parse_role_options(a.argc(), a.argv(), p, "test role", &r.options, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

TEST(RoleOptions, ParsesEveryOptionIntoItsField) {
  const auto r = role(app::RoleProgram::kVehicle,
                      {"--scenario", "s.yaml", "--id", "3", "--domain", "17", "--timeout", "2.5", "--out", "o",
                       "--transport", "udp", "--interfaces", "10.0.0.1", "--peers", "10.0.0.2,10.0.0.3",
                       "--peer-range", "2", "--hold-sample", "20", "--sensor", "udp:5000", "--log-level", "debug"});
  ASSERT_TRUE(r.outcome.proceed) << r.err;
  EXPECT_EQ(r.options.scenario, "s.yaml");
  EXPECT_EQ(r.options.id, 3);
  EXPECT_EQ(r.options.domain, 17);
  EXPECT_DOUBLE_EQ(r.options.timeout_s, 2.5);
  EXPECT_TRUE(r.options.transport_given);
  EXPECT_EQ(r.options.transport.initial_peers, (std::vector<std::string>{"10.0.0.2", "10.0.0.3"}));
  EXPECT_EQ(r.options.transport.max_initial_peers_range, 2);
  EXPECT_DOUBLE_EQ(r.options.hold_sample_s, 20.0);
  EXPECT_EQ(r.options.sensor, "udp:5000");
}

TEST(RoleOptions, Ros2NamesComeFromTheFlagOrTheScenario) {
  io::Scenario s;
  const auto plain = role(app::RoleProgram::kVehicle, {"--scenario", "s.yaml", "--id", "0"});
  ASSERT_TRUE(plain.outcome.proceed) << plain.err;
  EXPECT_FALSE(app::role_transport(plain.options, s).ros2_names);
  EXPECT_FALSE(app::role_navsatfix(plain.options, s));
  const auto flag = role(app::RoleProgram::kServer, {"--scenario", "s.yaml", "--ros2-names"});
  ASSERT_TRUE(flag.outcome.proceed) << flag.err;
  EXPECT_TRUE(app::role_transport(flag.options, s).ros2_names);
  EXPECT_TRUE(app::role_navsatfix(flag.options, s));  // fixes follow ROS 2 names by default
  s.dds.navsatfix = false;
  EXPECT_FALSE(app::role_navsatfix(flag.options, s));
  s = io::Scenario{};
  s.dds.ros2_names = true;  // the scenario's dds.ros2_names, with the transport given too
  const auto udp = role(app::RoleProgram::kNode, {"--scenario", "s.yaml", "--id", "1", "--transport", "udp",
                                                  "--interfaces", "10.0.0.1", "--peers", "10.0.0.2"});
  ASSERT_TRUE(udp.outcome.proceed) << udp.err;
  EXPECT_TRUE(app::role_transport(udp.options, s).ros2_names);
}

TEST(RoleOptions, AutoIdAndTheZoneAliasAreAccepted) {
  EXPECT_EQ(role(app::RoleProgram::kNode, {"--scenario", "s", "--id", "auto"}).options.id, app::RoleOptions::kAutoId);
  EXPECT_EQ(role(app::RoleProgram::kNode, {"--scenario", "s", "--zone", "2"}).options.id, 2);
}

TEST(RoleOptions, PauseGuidanceIsTwoNumbers) {
  const auto r = role(app::RoleProgram::kServer, {"--scenario", "s", "--pause-guidance", "5:3"});
  ASSERT_TRUE(r.outcome.proceed) << r.err;
  EXPECT_DOUBLE_EQ(r.options.pause_guidance_at_s, 5.0);
  EXPECT_DOUBLE_EQ(r.options.pause_guidance_for_s, 3.0);
  for (const char* bad : {"5", "5:x", "x:3", "5:0", "-1:3"}) {
    const auto b = role(app::RoleProgram::kServer, {"--scenario", "s", "--pause-guidance", bad});
    EXPECT_EQ(b.outcome.exit_code, 2) << bad;
    EXPECT_NE(b.err.find("--pause-guidance"), std::string::npos) << b.err;
  }
}

TEST(RoleOptions, BadValuesExitTwoNamingTheOption) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--scenario", "s", "--id", "0", "--timeout", "abc"}, "--timeout"},
      {{"--scenario", "s", "--id", "0", "--timeout", "-1"}, "--timeout"},
      {{"--scenario", "s", "--id", "0", "--hold-sample", "1x"}, "--hold-sample"},
      {{"--scenario", "s", "--id", "0", "--hold-sample", "0"}, "--hold-sample"},
      {{"--scenario", "s", "--id", "0", "--domain", "233"}, "--domain"},
      {{"--scenario", "s", "--id", "0", "--domain", "1.5"}, "--domain"},
      {{"--scenario", "s", "--id", "-3"}, "--id"},
      {{"--scenario", "s", "--id", "two"}, "--id"},
      {{"--scenario", "s", "--id", "0", "--peer-range", "0"}, "--peer-range"},
      {{"--scenario", "s", "--id", "0", "--log-level", "loud"}, "--log-level"},
      {{"--scenario", "s", "--id", "0", "--transport", "carrier-pigeon"}, "--transport"},
      {{"--scenario", "s", "--id", "0", "--transport", "udp"}, "--transport"},  // udp needs --interfaces
      {{"--scenario", "s", "--id", "0", "--timeout"}, "--timeout"},              // no value
      {{"--scenario", "s", "--id", "0", "--frobnicate"}, "--frobnicate"},
      {{"--id", "0"}, "--scenario"},
      {{"--scenario", "s"}, "--id"},
  };
  for (const auto& [args, option] : cases) {
    const auto r = role(app::RoleProgram::kVehicle, args);
    EXPECT_FALSE(r.outcome.proceed) << option;
    EXPECT_EQ(r.outcome.exit_code, 2) << option << ": " << r.err;
    EXPECT_NE(r.err.find(option), std::string::npos) << option << ": " << r.err;
    EXPECT_NE(r.err.find("aquafel-vehicle"), std::string::npos) << r.err;
  }
}

TEST(RoleOptions, RoleSpecificOptionsBelongToTheirRole) {
  EXPECT_EQ(role(app::RoleProgram::kServer, {"--scenario", "s", "--hold-sample", "3"}).outcome.exit_code, 2);
  EXPECT_EQ(role(app::RoleProgram::kServer, {"--scenario", "s", "--id", "1"}).outcome.exit_code, 2);
  EXPECT_EQ(role(app::RoleProgram::kVehicle, {"--scenario", "s", "--id", "1", "--pause-guidance", "1:1"})
                .outcome.exit_code,
            2);
}

TEST(RoleOptions, HelpIsGeneratedAndExitsZero) {
  const auto r = role(app::RoleProgram::kVehicle, {"--help"});
  EXPECT_FALSE(r.outcome.proceed);
  EXPECT_EQ(r.outcome.exit_code, 0);
  for (const char* s : {"Usage", "test role", "--scenario", "--hold-sample", "--waypoints", "--pki", "--timeout"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(RunOptions, ParsesAndChecks) {
  auto run = [](std::vector<std::string> args, tools::RunOptions* o, std::string* err) {
    Argv a(std::move(args));
    std::ostringstream out, e;
    const auto r = tools::parse_run_options(a.argc(), a.argv(), o, out, e);
    *err = e.str();
    return r;
  };
  tools::RunOptions o;
  std::string err;
  ASSERT_TRUE(run({"s.yaml", "--out", "d", "--fault", "{loss: 0.2}", "--fault", "{at: 0.4, kill: vehicle/2}",
                   "--timeout", "30", "--no-figures", "--domain", "3", "--ros2-names"},
                  &o, &err)
                  .proceed)
      << err;
  EXPECT_EQ(o.scenario_path, "s.yaml");
  EXPECT_EQ(o.fault_texts.size(), 2u);
  EXPECT_FALSE(o.figures);
  EXPECT_DOUBLE_EQ(o.timeout_s, 30.0);
  EXPECT_EQ(o.domain, 3);
  EXPECT_TRUE(o.ros2_names);
  for (const auto& [args, option] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"s.yaml", "--out", "d", "--timeout", "soon"}, "--timeout"},
           {{"s.yaml", "--out", "d", "--timeout", "0"}, "--timeout"},
           {{"s.yaml", "--out", "d", "--domain", "x"}, "--domain"},
           {{"s.yaml"}, "--out"},
           {{"s.yaml", "--out", "d", "--capture", "f.pcap"}, "--capture"},
           {{"s.yaml", "--out", "d", "--in-process", "--isolate"}, "--isolate"},
           {{"a.yaml", "b.yaml", "--out", "d"}, "b.yaml"}}) {
    tools::RunOptions x;
    const auto r = run(args, &x, &err);
    EXPECT_EQ(r.exit_code, 2) << option << ": " << err;
    EXPECT_NE(err.find(option), std::string::npos) << option << ": " << err;
  }
}

TEST(ExperimentOptions, ParsesAndChecks) {
  auto parse = [](std::vector<std::string> args, tools::ExperimentOptions* o, std::string* err) {
    Argv a(std::move(args));
    std::ostringstream out, e;
    const auto r = tools::parse_experiment_options(a.argc(), a.argv(), o, out, e);
    *err = e.str();
    return r;
  };
  tools::ExperimentOptions o;
  std::string err;
  ASSERT_TRUE(parse({"--out", "d", "--planner", "lawnmower", "--planner", "classic_pso", "--repeats", "3",
                     "--set", "lambda=0.5", "--set", "fusion=bcm", "--profile", "improved"},
                    &o, &err)
                  .proceed)
      << err;
  EXPECT_EQ(o.planners.size(), 2u);
  EXPECT_EQ(o.repeats, 3);
  EXPECT_EQ(o.profile, Profile::kImproved);
  ASSERT_EQ(o.overrides.size(), 2u);
  EXPECT_EQ(o.overrides[1].first, "fusion");
  tools::ExperimentOptions m;
  ASSERT_TRUE(parse({"--out", "d", "--parameters", "3", "--single-parameter", "2"}, &m, &err).proceed) << err;
  EXPECT_EQ(m.parameters, 3);
  EXPECT_EQ(m.single_parameter, 2);
  for (const auto& [args, option] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--out", "d", "--repeats", "0"}, "--repeats"},
           {{"--out", "d", "--vehicles", "four"}, "--vehicles"},
           {{"--out", "d", "--threads", "0"}, "--threads"},
           {{"--out", "d", "--planner", "spiral"}, "--planner"},
           {{"--out", "d", "--profile", "fast"}, "--profile"},
           {{"--out", "d", "--total-km", "-5"}, "--total-km"},
           {{"--out", "d", "--set", "lambda"}, "--set"},
           {{"--out", "d", "--set", "lambda=abc"}, "--set"},
           {{"--out", "d", "--set", "no_such_key=1"}, "--set"},
           {{"--out", "d", "--parameters", "9"}, "--parameters"},
           {{"--out", "d", "--parameters", "2", "--single-parameter", "2"}, "--single-parameter"},
           {{"--out", "d", "--set", "index=best"}, "--set"},
           {{"--planner", "all"}, "--out"}}) {
    tools::ExperimentOptions x;
    const auto r = parse(args, &x, &err);
    EXPECT_EQ(r.exit_code, 2) << option << ": " << err;
    EXPECT_NE(err.find(option), std::string::npos) << option << ": " << err;
  }
}

}  // namespace

// ---- file descriptors of the onboard interfaces ---------------------------------------------
#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <type_traits>

#include "aquafel/app/unique_fd.hpp"

namespace {
int open_fds() {
  int n = 0;
  if (DIR* d = opendir("/proc/self/fd")) {
    while (readdir(d)) ++n;
    closedir(d);
  }
  return n;
}

TEST(UniqueFd, IsMoveOnlyAndClosesOnce) {
  static_assert(!std::is_copy_constructible_v<aquafel::app::UniqueFd>);
  static_assert(!std::is_copy_assignable_v<aquafel::app::UniqueFd>);
  static_assert(std::is_nothrow_move_constructible_v<aquafel::app::UniqueFd>);
  const int before = open_fds();
  {
    aquafel::app::UniqueFd a(::open("/dev/null", O_RDONLY));
    ASSERT_TRUE(a);
    aquafel::app::UniqueFd b = std::move(a);
    EXPECT_FALSE(a);
    EXPECT_TRUE(b);
    EXPECT_EQ(open_fds(), before + 1);
  }
  EXPECT_EQ(open_fds(), before);
}

TEST(OpenUdp, LeaksNoSocketWhenItFails) {
  const int before = open_fds();
  EXPECT_THROW(aquafel::app::open_udp("not-an-address", 5000, true), std::invalid_argument);
  EXPECT_THROW(aquafel::app::open_udp("127.0.0.1", 0, true), std::invalid_argument);  // no port
  // A port in use (bound here, on loopback; nothing is sent): the second bind fails.
  aquafel::app::UniqueFd held(::socket(AF_INET, SOCK_DGRAM, 0));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(held.get(), reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ASSERT_EQ(::getsockname(held.get(), reinterpret_cast<sockaddr*>(&a), &len), 0);
  EXPECT_THROW(aquafel::app::open_udp("127.0.0.1", ntohs(a.sin_port), true), std::runtime_error);
  held.reset();
  EXPECT_EQ(open_fds(), before);
}
}  // namespace

// ---- progress of long experiments -----------------------------------------------------------
#include "experiment/progress.hpp"

namespace {
TEST(Progress, LineShowsRunsElapsedAndEta) {
  EXPECT_EQ(aquafel::tools::format_duration(42.4), "42s");
  EXPECT_EQ(aquafel::tools::format_duration(187), "3m07s");
  EXPECT_EQ(aquafel::tools::format_duration(3725), "1h02m");
  const std::string l = aquafel::tools::progress_line(10, 40, "lawnmower seed 1", 62.0);
  EXPECT_NE(l.find("[######..................] 10/40  25%"), std::string::npos) << l;
  EXPECT_NE(l.find("lawnmower seed 1  1m02s, ETA 3m06s"), std::string::npos) << l;  // 6.2 s per run, 30 left
  EXPECT_EQ(aquafel::tools::progress_line(40, 40, "x", 10.0).find("ETA"), std::string::npos);
}

TEST(Progress, IsSilentWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  aquafel::tools::Progress p(f, true);
  EXPECT_FALSE(p.drawing());
  p.update(1, 2, "x");
  EXPECT_EQ(std::ftell(f), 0L);
  std::fclose(f);
}
}  // namespace
