#include "yaml_config.hpp"

#include <filesystem>
#include <set>
#include <sstream>
#include <vector>

#include "graspga/core/error.hpp"
#include "graspga/pipeline/params.hpp"

namespace graspga::app {

void apply_config_file(CLI::App& cmd, const std::string& path) {
  for (const auto& [name, values] : read_config(path)) {  // the file's entries, checked
    CLI::Option* opt = cmd.get_option_no_throw("--" + name);
    if (!opt || name == "config" || name == "help")
      throw Error(ErrorKind::kUsage,
                  path + ": unknown option '" + name + "' (see graspga " + cmd.get_name() + " --help)");
    if (opt->count() > 0) continue;  // the command line wins
    for (const auto& v : values) opt->add_result(v);
    try {
      opt->run_callback();
    } catch (const CLI::Error& e) {
      throw Error(ErrorKind::kUsage, path + ": '" + name + "': " + e.what());
    }
  }
}

std::string describe_options(const CLI::App& cmd, const std::set<std::string>& skip) {
  std::ostringstream out;
  for (const CLI::Option* opt : cmd.get_options()) {
    if (opt->get_lnames().empty()) continue;
    const std::string name = opt->get_lnames()[0];
    if (name == "help" || name == "config" || name == "print-config" || skip.count(name)) continue;
    std::vector<std::string> values;
    if (opt->count() > 0)
      values = opt->results();
    else if (!opt->get_default_str().empty())
      values = {opt->get_default_str()};
    // A list's default reads "[a,b]": its items.
    if (values.size() == 1 && values[0].size() >= 2 && values[0].front() == '[' && values[0].back() == ']') {
      const std::string items = values[0].substr(1, values[0].size() - 2);
      values.clear();
      std::string item;
      std::istringstream in(items);
      while (std::getline(in, item, ',')) values.push_back(item);
    }
    const std::string note = "  # " + opt->get_description() + (opt->count() ? "" : " (default)");
    if (values.empty()) {  // not set and no default: shown, but as a comment, so the file reads back
      out << "# " << name << ":"
          << "  # " << opt->get_description() << " (not set)\n";
      continue;
    }
    // A flag given: its results are "true"-like; a flag's default is empty, so it is skipped above.
    std::string value;
    if (values.size() == 1 && opt->get_expected_max() <= 1) {
      value = yaml_quoted(values[0]);
    } else {
      for (std::size_t i = 0; i < values.size(); ++i) value += (i ? ", " : "") + yaml_quoted(values[i]);
      value = "[" + value + "]";
    }
    out << name << ": " << value << note << "\n";
  }
  return out.str();
}

}  // namespace graspga::app
