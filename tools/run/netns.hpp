#pragma once
/// A private test network for --isolate: one network namespace per process ("host"), each with a
/// veth whose other end is on a bridge inside a separate "switch" namespace. Nothing is attached
/// to the machine's own namespace, so no packet can leave; an nftables counter on the bridge
/// counts any packet addressed outside the test subnet (expected 0). Everything is removed in
/// the destructor. Needs root (ip, nft from iproute2 / nftables).
#include <string>
#include <utility>
#include <vector>

namespace aquafel::tools {

class IsolatedNetwork {
 public:
  struct Host {
    std::string name;     ///< h0, h1, ...
    std::string netns;    ///< namespace name
    std::string address;  ///< IPv4 address of its interface
    std::string veth;     ///< its port on the bridge (switch namespace)
  };
  /// Throws std::runtime_error naming the failing command (and removes what it made).
  /// `subnet` = the first three octets ("" = a free 10.231.N), host i gets .(first + i).
  explicit IsolatedNetwork(int hosts, const std::string& subnet = "", int first = 1);
  ~IsolatedNetwork();
  IsolatedNetwork(const IsolatedNetwork&) = delete;
  IsolatedNetwork& operator=(const IsolatedNetwork&) = delete;

  int size() const { return static_cast<int>(hosts_.size()); }
  /// The switch namespace (its bridge is br0: every frame between the hosts crosses it).
  const std::string& switch_netns() const { return switch_ns_; }
  const Host& host(int i) const { return hosts_.at(i); }
  /// Comma-separated addresses of every other host (unicast initial peers).
  std::string peer_list(int i) const;
  /// (tx_bytes, rx_bytes) of host i's interface, everything on the wire.
  std::pair<unsigned long long, unsigned long long> counters(int i) const;
  /// Every host's (tx_bytes, rx_bytes) at once, read from its bridge port (one command).
  std::vector<std::pair<unsigned long long, unsigned long long>> all_counters() const;
  /// Packets the bridge saw addressed outside the subnet.
  unsigned long long leaked_packets() const;
  /// Drops every frame crossing the bridge with probability p (nftables numgen), both ways.
  void set_loss(double p);
  /// Shapes host i's link to `kbps` kbit/s each way (tc tbf on both ends of its veth).
  void shape(int i, double kbps);
  /// Cuts host i off the bridge (both ways) or reconnects it.
  void partition(int i, bool cut);
  /// Frames dropped by set_loss / partition so far.
  unsigned long long dropped_packets() const;

 private:
  void teardown();
  unsigned long long chain_packets(const std::string& chain) const;
  std::string prefix_;
  std::string subnet_;
  std::string switch_ns_;
  std::vector<Host> hosts_;
  std::vector<bool> cut_;
};

}  // namespace aquafel::tools
