#pragma once
/// The outcome of a command-line parse (light header: no CLI11 in it).
namespace aquafel::cli {

/// What `main` does after a parse: go on, or return `exit_code` (0 after --help, 2 on bad usage).
struct Outcome {
  bool proceed = true;
  int exit_code = 0;
  static Outcome go() { return {}; }
  static Outcome exit(int code) { return {false, code}; }
};

/// Exit status of a usage error (the shells' and getopt's convention).
constexpr int kUsageExit = 2;

}  // namespace aquafel::cli
