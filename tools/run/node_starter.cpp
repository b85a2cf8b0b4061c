#include "run/node_starter.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace aquafel::tools {

NodeStarter::NodeStarter(std::string progress_path, int nodes, std::function<int(int)> node_index,
                         std::function<Start(int, const std::vector<int>&)> start_of, double join_interval_s)
    : progress_path_(std::move(progress_path)),
      nodes_(nodes),
      node_index_(std::move(node_index)),
      start_of_(std::move(start_of)),
      stagger_s_(std::max(kStaggerS, join_interval_s)) {}

void NodeStarter::tick(ProcessControl& control, double elapsed_s) {
  if (done_) return;
  if (zones_ >= 0) {  // the plan is known: the next node, once the last one had its share of the CPU
    if (elapsed_s - last_start_ < stagger_s_) return;
    const int k = next_;
    const Start s = start_of_(k, assignment_);
    control.start(node_index_(k), s.args, s.netns);
    last_start_ = elapsed_s;
    if (++next_ < std::min(zones_, nodes_)) return;
    std::fprintf(stderr, "aquafel-run: started %d zone node(s) by %.2f s\n", next_, elapsed_s);
    done_ = true;
    return;
  }
  if (elapsed_s - last_read_ < 0.02) return;
  last_read_ = elapsed_s;
  std::ifstream in(progress_path_);
  if (!in) return;
  std::stringstream ss;
  ss << in.rdbuf();
  const auto j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.contains("plan")) return;  // being replaced, or no plan yet
  zones_ = j["plan"].at("zones").get<int>();
  assignment_ = j["plan"].at("assignment").get<std::vector<int>>();
  std::fprintf(stderr, "aquafel-run: the plan has %d zone(s) at %.2f s: starting their nodes\n", zones_, elapsed_s);
  started_at_ = elapsed_s;
  if (std::min(zones_, nodes_) <= 0) {
    done_ = true;
    return;
  }
  tick(control, elapsed_s);  // the first at once
}

}  // namespace aquafel::tools
