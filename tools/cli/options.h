// The command line's option tables: each command lists its options once (name, value, help);
// that table parses argv strictly (unknown options, missing values, bad numbers and ranges are
// one error naming the option; an option given again takes the later value) and prints the
// command's usage. A value not given is std::nullopt,
// never a marker default.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vgrasp::cli {

struct Option {
  const char* name;   // "--rounds"
  const char* value;  // "K" (shown in the usage); nullptr for a flag
  const char* help;   // one or more lines; the default, where there is one, in the text
};

class Options {
 public:
  // Parses argv[first..argc); throws vgrasp::Error for anything not in `table`.
  Options(const std::string& command, const std::vector<Option>& table, int argc, char** argv,
          int first);
  bool flag(const char* name) const;
  std::optional<std::string> text(const char* name) const;
  // Checked integers and numbers: "--rounds: expected an integer in 1..1000, got 'x'".
  std::optional<long long> integer(const char* name, long long lo, long long hi) const;
  std::optional<uint64_t> seed(const char* name, uint64_t lo = 0) const;
  // The first of `count` consecutive seeds S, S+1, ... (rounds): the default when not given; the
  // last may not pass 2^64 - 1 (it would wrap around to seed 0).
  uint64_t first_seed(const char* name, uint64_t fallback, long long count, uint64_t lo = 0) const;
  std::optional<double> number(const char* name, double lo, double hi) const;
  // Comma-separated lists.
  std::optional<std::vector<std::string>> list(const char* name) const;
  std::optional<std::vector<double>> numbers(const char* name) const;
  const std::string& command() const { return command_; }
  // The options as given (name, value; "" for a flag), in order: to run the same command again
  // elsewhere (a Slurm task).
  const std::vector<std::pair<std::string, std::string>>& given() const { return given_; }

 private:
  const Option& spec(const char* name) const;  // throws if the command has no such option
  std::string command_;
  std::vector<Option> table_;
  std::vector<std::pair<std::string, std::string>> given_;  // name, value ("" for flags)
};

std::string usage(const std::vector<Option>& table);

// "a,b,,c" -> {"a", "b", "c"}
std::vector<std::string> split_list(const std::string& v);
// A scene name (steps, pillars, tabletop) or a YAML file; throws naming the option.
std::string scene_path(const std::string& name_or_file);

}  // namespace vgrasp::cli
