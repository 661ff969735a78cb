#include "args.hpp"

#include "eyesim/engine/errors.hpp"

namespace eyesim::cli {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& value_options,
           const std::set<std::string>& flags) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    const bool registered_short = value_options.count(a) > 0 || flags.count(a) > 0;
    if ((a.rfind("--", 0) != 0 || a == "--") && !registered_short) {
      positionals_.push_back(a);
      continue;
    }
    std::string name = a, value;
    bool has_inline = false;
    if (const auto eq = a.find('='); eq != std::string::npos) {
      name = a.substr(0, eq);
      value = a.substr(eq + 1);
      has_inline = true;
    }
    if (name == "--help" || flags.count(name)) {
      if (has_inline) throw InputError(name, "takes no value");
      flags_.insert(name);
    } else if (value_options.count(name)) {
      if (!has_inline) {
        if (i + 1 >= argv.size() || argv[i + 1].rfind("--", 0) == 0)
          throw InputError(name, "needs a value");
        value = argv[++i];
      }
      if (values_.count(name)) throw InputError(name, "given twice");
      values_[name] = value;
    } else {
      throw InputError(name, "unknown option (see --help)");
    }
  }
}

std::optional<std::string> Args::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::value_or(const std::string& name, const std::string& fallback) const {
  return value(name).value_or(fallback);
}

}  // namespace eyesim::cli
