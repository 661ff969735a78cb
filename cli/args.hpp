#pragma once
// Command-line arguments of one subcommand: "--key value", "--key=value", boolean flags and
// positionals. Every problem is an InputError naming the argument (exit code 2).
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace eyesim::cli {

class Args {
 public:
  /// `value_options`: options that take a value; `flags`: options that do not. "--help" is
  /// always a flag. Throws InputError for an unknown option or a missing value.
  Args(const std::vector<std::string>& argv, const std::set<std::string>& value_options,
       const std::set<std::string>& flags);

  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  std::string value_or(const std::string& name, const std::string& fallback) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positionals_;
};

}  // namespace eyesim::cli
