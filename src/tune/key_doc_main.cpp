// uamc_key_doc: the key tables of campaign and tuning files, generated from campaign_keys()
// and tune_keys().
//   uamc_key_doc campaign|tuning                 print the table's markdown
//   uamc_key_doc campaign|tuning --update FILE   replace the generated block of FILE in place
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "campaign/campaign.h"
#include "tune/tune_spec.h"

int main(int argc, char** argv) {
  const std::string which = argc > 1 ? argv[1] : "";
  const uamc::keys::Table* t = which == "campaign" ? &uamc::campaign_keys() : which == "tuning" ? &uamc::tune::tune_keys() : nullptr;
  if (t && argc == 2) {
    std::cout << t->markdown();
    return 0;
  }
  if (t && argc == 4 && std::string(argv[2]) == "--update") {
    const std::string path = argv[3];
    std::ifstream in(path);
    if (!in) {
      std::cerr << path << ": error: cannot read\n";
      return 2;
    }
    std::ostringstream text;
    text << in.rdbuf();
    const std::string doc = uamc::keys::with_generated_block(text.str(), *t);
    if (doc.empty()) {
      std::cerr << path << ": error: expected the markers '" << t->begin_marker() << "' and '" << t->end_marker() << "'\n";
      return 2;
    }
    std::ofstream out(path);
    out << doc;
    return out ? 0 : 1;
  }
  std::cerr << "usage: uamc_key_doc campaign|tuning [--update FILE]\n";
  return 2;
}
