// uamc_scenario_doc: the scenario key reference generated from the schema table.
//   uamc_scenario_doc                      print schema_markdown()
//   uamc_scenario_doc --update FILE        replace the generated block of FILE in place
//   uamc_scenario_doc --defaults           print the resolved default scenario (YAML)
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "config/scenario_yaml.h"

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode.empty()) {
    std::cout << uamc::schema_markdown();
    return 0;
  }
  if (mode == "--defaults" && argc == 2) {
    std::cout << uamc::emit_scenario(uamc::Scenario{});
    return 0;
  }
  if (mode == "--update" && argc == 3) {
    const std::string path = argv[2];
    std::ifstream in(path);
    if (!in) {
      std::cerr << path << ": error: cannot read\n";
      return 2;
    }
    std::ostringstream text;
    text << in.rdbuf();
    std::string doc = text.str();
    const std::string begin = uamc::kSchemaBeginMarker, end = uamc::kSchemaEndMarker;
    const size_t b = doc.find(begin), e = doc.find(end);
    if (b == std::string::npos || e == std::string::npos || e < b) {
      std::cerr << path << ": error: expected the markers '" << begin << "' and '" << end << "'\n";
      return 2;
    }
    doc = doc.substr(0, b + begin.size()) + "\n" + uamc::schema_markdown() + doc.substr(e);
    std::ofstream out(path);
    out << doc;
    return out ? 0 : 1;
  }
  std::cerr << "usage: uamc_scenario_doc [--update FILE | --defaults]\n";
  return 2;
}
