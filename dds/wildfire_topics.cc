// wildfire_topics: prints the topic table (dds/topics.h), or one identity's
// DDS Security allow rules made from it (scripts/make_keystore.sh writes them
// into each identity's permissions document).
#include <cstdio>
#include <stdexcept>

#include "config/flags.h"
#include "dds/topics.h"

int main(int argc, char** argv) {
  using namespace wildfire;
  std::string rules;
  FlagSet flags("wildfire_topics",
                "Prints the topic table of wildfire-swarm as Markdown, or with --rules the DDS\n"
                "Security <allow_rule> elements of one identity's grant, made from the table.");
  flags.String("rules", &rules, "IDENTITY", "fire_server, ground_station or uav_<id>");
  try {
    if (!flags.Parse(argc, argv)) {
      std::fputs(flags.Usage().c_str(), stdout);
      return 0;
    }
    std::fputs((flags.Given("rules") ? PermissionRules(rules) : TopicTable()).c_str(), stdout);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wildfire_topics: %s\n", e.what());
    return 2;
  }
}
