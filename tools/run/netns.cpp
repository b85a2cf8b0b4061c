#include "run/netns.hpp"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace aquafel::tools {
namespace {
std::string run(const std::string& cmd, bool check = true) {
  std::array<char, 4096> buf{};
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) throw std::runtime_error("cannot run: " + cmd);
  while (fgets(buf.data(), int(buf.size()), p)) out += buf.data();
  const int rc = pclose(p);
  if (check && rc != 0) throw std::runtime_error("'" + cmd + "' failed: " + out);
  return out;
}
}  // namespace

IsolatedNetwork::IsolatedNetwork(int hosts, const std::string& subnet, int first) {
  if (geteuid() != 0) throw std::runtime_error("--isolate needs root (network namespaces)");
  if (hosts < 1 || hosts > 200) throw std::runtime_error("--isolate: bad number of hosts");
  const int tag = getpid() % 200 + 20;
  prefix_ = "aqf" + std::to_string(getpid());
  subnet_ = subnet.empty() ? "10.231." + std::to_string(tag) : subnet;
  if (first < 1 || first + hosts > 254) throw std::runtime_error("--isolate: too many hosts for a /24");
  switch_ns_ = prefix_ + "-sw";
  try {
    run("ip netns add " + switch_ns_);
    run("ip -n " + switch_ns_ + " link add br0 type bridge");
    run("ip -n " + switch_ns_ + " link set br0 up");
    run("ip netns exec " + switch_ns_ + " nft add table bridge aqf");
    run("ip netns exec " + switch_ns_ +
        " nft add chain bridge aqf watch '{ type filter hook forward priority 0; }'");
    // Scripted faults: partitions, then random loss, before the watch counter.
    run("ip netns exec " + switch_ns_ +
        " nft add chain bridge aqf part '{ type filter hook forward priority -20; }'");
    run("ip netns exec " + switch_ns_ +
        " nft add chain bridge aqf loss '{ type filter hook forward priority -10; }'");
    run("ip netns exec " + switch_ns_ + " nft add rule bridge aqf watch ip daddr != " + subnet_ +
        ".0/24 counter");
    for (int i = 0; i < hosts; ++i) {
      const std::string veth = "v" + std::to_string(getpid() % 100000) + "x" + std::to_string(i);
      Host h{"h" + std::to_string(i), prefix_ + "-h" + std::to_string(i),
             subnet_ + "." + std::to_string(i + first), veth};
      run("ip netns add " + h.netns);
      run("ip -n " + h.netns + " link set lo up");
      run("ip link add " + veth + " netns " + switch_ns_ + " type veth peer name eth0 netns " + h.netns);
      run("ip -n " + switch_ns_ + " link set " + veth + " master br0 up");
      run("ip -n " + h.netns + " addr add " + h.address + "/24 dev eth0");
      run("ip -n " + h.netns + " link set eth0 up");
      hosts_.push_back(h);
      cut_.push_back(false);
    }
  } catch (...) {
    teardown();
    throw;
  }
}

IsolatedNetwork::~IsolatedNetwork() { teardown(); }

void IsolatedNetwork::teardown() {
  for (const auto& h : hosts_) run("ip netns del " + h.netns, false);
  hosts_.clear();
  if (!switch_ns_.empty()) run("ip netns del " + switch_ns_, false);
  switch_ns_.clear();
}

std::string IsolatedNetwork::peer_list(int i) const {
  std::string out;
  for (int k = 0; k < size(); ++k)
    if (k != i) out += (out.empty() ? "" : ",") + hosts_[k].address;
  return out;
}

std::pair<unsigned long long, unsigned long long> IsolatedNetwork::counters(int i) const {
  const auto j = nlohmann::json::parse(run("ip -n " + hosts_.at(i).netns + " -s -j link show dev eth0"));
  const auto& s = j.at(0).at("stats64");
  return {s.at("tx").at("bytes").get<unsigned long long>(), s.at("rx").at("bytes").get<unsigned long long>()};
}

std::vector<std::pair<unsigned long long, unsigned long long>> IsolatedNetwork::all_counters() const {
  const auto j = nlohmann::json::parse(run("ip -n " + switch_ns_ + " -s -j link show master br0"));
  std::vector<std::pair<unsigned long long, unsigned long long>> out(hosts_.size(), {0, 0});
  for (const auto& port : j)
    for (std::size_t i = 0; i < hosts_.size(); ++i)
      if (port.at("ifname").get<std::string>() == hosts_[i].veth) {
        const auto& s = port.at("stats64");  // the port receives what the host sends
        out[i] = {s.at("rx").at("bytes").get<unsigned long long>(), s.at("tx").at("bytes").get<unsigned long long>()};
      }
  return out;
}

void IsolatedNetwork::shape(int i, double kbps) {
  // A token bucket: rate kbit/s, a burst of 3 full frames, at most 2 s of queue (then drops).
  const std::string rate = std::to_string(static_cast<long>(kbps)) + "kbit";
  const std::string tbf = " root tbf rate " + rate + " burst 4500 latency 2000ms";
  run("ip netns exec " + hosts_.at(i).netns + " tc qdisc replace dev eth0" + tbf);
  run("ip netns exec " + switch_ns_ + " tc qdisc replace dev " + hosts_.at(i).veth + tbf);
}

unsigned long long IsolatedNetwork::chain_packets(const std::string& chain) const {
  const auto j = nlohmann::json::parse(run("ip netns exec " + switch_ns_ + " nft -j list chain bridge aqf " + chain));
  unsigned long long n = 0;
  for (const auto& item : j.at("nftables"))
    if (item.contains("rule"))
      for (const auto& e : item["rule"].at("expr"))
        if (e.contains("counter")) n += e["counter"].at("packets").get<unsigned long long>();
  return n;
}

unsigned long long IsolatedNetwork::leaked_packets() const { return chain_packets("watch"); }

}  // namespace aquafel::tools

namespace aquafel::tools {

void IsolatedNetwork::set_loss(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::runtime_error("--isolate: loss must be in (0, 1)");
  run("ip netns exec " + switch_ns_ + " nft flush chain bridge aqf loss");
  const int per_mille = static_cast<int>(p * 1000.0 + 0.5);
  run("ip netns exec " + switch_ns_ + " nft add rule bridge aqf loss numgen random mod 1000 lt " +
      std::to_string(per_mille) + " counter drop");
}

void IsolatedNetwork::partition(int i, bool cut) {
  cut_.at(i) = cut;
  run("ip netns exec " + switch_ns_ + " nft flush chain bridge aqf part");
  for (int k = 0; k < size(); ++k) {
    if (!cut_[k]) continue;
    run("ip netns exec " + switch_ns_ + " nft add rule bridge aqf part iifname " + hosts_[k].veth + " counter drop");
    run("ip netns exec " + switch_ns_ + " nft add rule bridge aqf part oifname " + hosts_[k].veth + " counter drop");
  }
}

unsigned long long IsolatedNetwork::dropped_packets() const { return chain_packets("loss") + chain_packets("part"); }

}  // namespace aquafel::tools
