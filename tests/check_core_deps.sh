#!/usr/bin/env bash
# Fails when the pure core includes middleware or edge headers (DDS, logging, YAML/JSON, threads,
# clocks, files), or any third-party header other than Eigen and SuiteSparse's CHOLMOD.
# Usage: check_core_deps.sh CORE_DIR
set -u
core=${1:?usage: check_core_deps.sh CORE_DIR}
bad=$(grep -rnE '#include *[<"](fastdds|fastrtps|fastcdr|spdlog|fmt|yaml-cpp|nlohmann|cairo|thread|mutex|chrono|fstream|filesystem|condition_variable|future|iostream)[/>."]' "$core" || true)
if [ -n "$bad" ]; then
  echo "core includes edge headers:"; echo "$bad"; exit 1
fi
# Angle includes: the standard library (no '/', no '.h'), Eigen/..., cholmod*.h.
foreign=$(grep -rnE '#include *<' "$core" | grep -vE '#include *<([a-z_]+|Eigen/[A-Za-z]+|cholmod[a-z_]*\.h)>' || true)
if [ -n "$foreign" ]; then
  echo "core includes headers other than the standard library, Eigen and CHOLMOD:"; echo "$foreign"; exit 1
fi
echo "core is clean: $(grep -rh '#include <' "$core" | sort -u | tr '\n' ' ')"
