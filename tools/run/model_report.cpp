#include "run/model_report.hpp"

#include <sys/resource.h>

#include <algorithm>

namespace aquafel::tools {

nlohmann::json model_report(const ModelStats& m) {
  return {{"backend", m.backend},
          {"cells", m.cells},
          {"nodes", m.nodes},
          {"samples", m.samples},
          {"refreshes", m.refreshes},
          {"refresh_s_median", m.refresh_s_median},
          {"refresh_s_max", m.refresh_s_max}};
}

nlohmann::json peak_rss_report() {
  rusage self{}, children{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &children);
  // ru_maxrss is in kilobytes on Linux.
  return {{"self_mb", double(self.ru_maxrss) / 1024.0},
          {"largest_child_mb", double(children.ru_maxrss) / 1024.0},
          {"max_mb", double(std::max(self.ru_maxrss, children.ru_maxrss)) / 1024.0}};
}

}  // namespace aquafel::tools
