#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace trigrasp::cli {

// A small, strict parser for `--flag value`, `--flag=value`, `--switch` and positionals. Every
// error is an InputError naming the flag and the bad value, e.g.
// "--mu: expected a number, got 'abc'".
class Args {
 public:
  // value_flags take a value; switches do not. Anything else starting with "--" is an error
  // ("unknown option --x (see --help)"). "-" alone is a positional (standard input).
  Args(const std::vector<std::string>& args, const std::set<std::string>& value_flags,
       const std::set<std::string>& switches);

  bool Has(const std::string& flag) const;  // given at least once
  std::optional<std::string> Value(const std::string& flag) const;
  std::string String(const std::string& flag, const std::string& fallback) const;
  double Double(const std::string& flag, double fallback) const;
  long Long(const std::string& flag, long fallback) const;
  int Int(const std::string& flag, int fallback) const;
  std::uint64_t Seed(const std::string& flag, std::uint64_t fallback) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  bool help() const { return Has("--help"); }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> switches_given_;
  std::vector<std::string> positionals_;
};

}  // namespace trigrasp::cli
