#pragma once
/// The executables' command lines (CLI11): one parse outcome for every program, and the few
/// validators they share. A parser never exits the process: it returns what `main` returns.
#include <CLI/CLI.hpp>

#include "aquafel/cli/outcome.hpp"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <ostream>
#include <string>

namespace aquafel::cli {

/// `text` wrapped at `width` columns (existing line breaks kept; words never split).
inline std::string wrap(const std::string& text, std::size_t width) {
  std::string out, line, word;
  auto flush_word = [&] {
    if (word.empty()) return;
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() || line.back() == ' ' ? "" : " ") + word;
    word.clear();
  };
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : '\n';
    if (c == ' ') {
      if (word.empty() && line.empty()) line += ' ';  // keep a line's indentation
      else flush_word();
    } else if (c == '\n') {
      flush_word();
      out += line + (i < text.size() ? "\n" : "");
      line.clear();
    } else {
      word += c;
    }
  }
  return out;
}

/// CLI11's help with option texts wrapped to 100 columns.
class Formatter : public CLI::Formatter {
 public:
  std::string make_option_desc(const CLI::Option* opt) const override {
    return wrap(opt->get_description(), 100 - std::min<std::size_t>(get_column_width(), 60));
  }
};

/// The common set-up of a program's CLI::App: -h/--help, the wrapping formatter, the column of
/// the option texts.
inline void setup(CLI::App& app, std::size_t column_width) {
  app.set_help_flag("-h,--help", "this text");
  auto f = std::make_shared<Formatter>();
  f->column_width(column_width);
  app.formatter(f);
}

/// Prints "PROGRAM: PROBLEM (see --help)" to `err` and gives the usage outcome.
inline Outcome usage_error(std::ostream& err, const std::string& program, const std::string& problem) {
  err << program << ": " << problem << " (see --help)\n";
  return Outcome::exit(kUsageExit);
}

/// Parses argv with `app`: --help prints the generated help to `out` (exit 0); a CLI11 error
/// (unknown option, missing value, value that does not convert or is out of range: its message
/// names the option) is printed to `err` and gives exit 2.
inline Outcome parse(CLI::App& app, int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      app.exit(e, out, err);
      return Outcome::exit(0);
    }
    return usage_error(err, app.get_name(), e.what());
  }
  return Outcome::go();
}

/// "A:B" into two numbers (both must convert entirely); false when it is not that.
inline bool parse_pair(const std::string& text, char sep, double* a, double* b) {
  const auto c = text.find(sep);
  if (c == std::string::npos || c == 0 || c + 1 == text.size()) return false;
  const std::string l = text.substr(0, c), r = text.substr(c + 1);
  char* end = nullptr;
  *a = std::strtod(l.c_str(), &end);
  if (*end) return false;
  *b = std::strtod(r.c_str(), &end);
  return *end == '\0';
}

}  // namespace aquafel::cli
