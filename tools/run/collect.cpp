#include "run/collect.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "aquafel/io/formats.hpp"

namespace aquafel::tools {

std::vector<std::string> role_folders(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> tags;
  if (fs::exists(dir + "/roles"))
    for (const auto& e : fs::directory_iterator(dir + "/roles"))
      if (e.is_directory()) tags.push_back(e.path().filename().string());
  std::sort(tags.begin(), tags.end());
  if (tags.empty()) throw std::runtime_error("--collect: no role folders in " + dir + "/roles");
  return tags;
}

bool collect_containers(const std::string& dir, const std::vector<std::string>& tags, nlohmann::json& report) {
  bool ok = true;
  report["orphans"] = nlohmann::json::array();
  for (const auto& tag : tags) {
    const std::string role = tag.substr(0, tag.find('-'));
    const std::string wire = dir + "/roles/" + tag + "/wire.json";
    if (!std::filesystem::exists(wire)) {
      report["processes"].push_back({{"role", role}, {"tag", tag}, {"exit_code", nullptr}, {"killed", true}});
      std::fprintf(stderr, "aquafel-run: %s left no wire.json: its container was killed\n", tag.c_str());
      continue;
    }
    const auto w = nlohmann::json::parse(io::read_file(wire));
    const int code = w.at("exit_code").get<int>();
    report["processes"].push_back({{"role", role}, {"tag", tag}, {"exit_code", code}, {"killed", false}});
    report["traffic"]["interfaces"][tag] = {{"tx_bytes", w.at("tx_bytes")}, {"rx_bytes", w.at("rx_bytes")},
                                            {"tx_packets", w.at("tx_packets")}, {"rx_packets", w.at("rx_packets")}};
    if (code != 0) {
      ok = false;
      std::fprintf(stderr, "aquafel-run: %s exited with %d\n", tag.c_str(), code);
    }
  }
  return ok;
}

std::vector<Sample> read_sample_store(const std::string& path, long* lines) {
  std::vector<Sample> out;
  *lines = 0;
  std::ifstream in(path);
  std::string line;
  for (bool header = true; std::getline(in, line); header = false) {
    if (header || line.empty()) continue;
    ++*lines;
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    if (f.size() < 9) continue;
    try {
      Sample s;
      s.vehicle = std::stoi(f[1]);
      s.boot = static_cast<std::uint32_t>(std::stoul(f[2]));
      s.seq = std::stoull(f[3]);
      s.position = {std::stod(f[4]), std::stod(f[5])};
      s.value = std::stod(f[8]);
      if (f.size() >= 11) s.clock = std::stod(f[9]);  // ...,value,clock[,further parameters],status
      for (std::size_t k = 10; k + 1 < f.size(); ++k) s.extra.push_back(std::stod(f[k]));
      out.push_back(s);
    } catch (const std::exception&) {
      // counted in *lines, not placed on the map
    }
  }
  return out;
}

}  // namespace aquafel::tools
