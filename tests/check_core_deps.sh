#!/usr/bin/env bash
# Fails when the pure core includes middleware or edge headers (DDS, logging, YAML/JSON, threads,
# clocks, files). Usage: check_core_deps.sh CORE_DIR
set -u
core=${1:?usage: check_core_deps.sh CORE_DIR}
bad=$(grep -rnE '#include *[<"](fastdds|fastrtps|fastcdr|spdlog|fmt|yaml-cpp|nlohmann|cairo|thread|mutex|chrono|fstream|filesystem|condition_variable|future|iostream)[/>."]' "$core" || true)
if [ -n "$bad" ]; then
  echo "core includes edge headers:"; echo "$bad"; exit 1
fi
echo "core is clean: $(grep -rh '#include <' "$core" | sort -u | tr '\n' ' ')"
