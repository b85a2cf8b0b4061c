#include "run/node_starter.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace aquafel::tools {

NodeStarter::NodeStarter(std::string progress_path, int nodes, std::function<int(int)> node_index,
                         std::function<Start(int, const std::vector<int>&)> start_of)
    : progress_path_(std::move(progress_path)),
      nodes_(nodes),
      node_index_(std::move(node_index)),
      start_of_(std::move(start_of)) {}

void NodeStarter::tick(ProcessControl& control, double elapsed_s) {
  if (done_ || elapsed_s - last_read_ < 0.02) return;
  last_read_ = elapsed_s;
  std::ifstream in(progress_path_);
  if (!in) return;
  std::stringstream ss;
  ss << in.rdbuf();
  const auto j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.contains("plan")) return;  // being replaced, or no plan yet
  zones_ = j["plan"].at("zones").get<int>();
  const auto assignment = j["plan"].at("assignment").get<std::vector<int>>();
  for (int k = 0; k < nodes_ && k < zones_; ++k) {
    const Start s = start_of_(k, assignment);
    control.start(node_index_(k), s.args, s.netns);
  }
  std::fprintf(stderr, "aquafel-run: the plan has %d zone(s): started %d zone node(s) at %.2f s\n", zones_,
               std::min(zones_, nodes_), elapsed_s);
  started_at_ = elapsed_s;
  done_ = true;
}

}  // namespace aquafel::tools
