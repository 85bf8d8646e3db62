// The topic table (dds/topics.h): complete, consistent with idl/qos.xml, and
// the permissions made from it grant each identity exactly its topics.
#include "dds/topics.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

namespace wildfire {
namespace {

std::set<std::string> QosProfiles(const char* kind) {
  std::ifstream in(WILDFIRE_QOS_XML);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  std::set<std::string> names;
  const std::regex re(std::string("<") + kind + " profile_name=\"([a-z_]+)\"");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), re); it != std::sregex_iterator(); ++it)
    names.insert((*it)[1]);
  return names;
}

// (publish|subscribe, topic, partition) of every rule of an identity's grant.
std::set<std::string> Grants(const std::string& identity) {
  const std::string rules = PermissionRules(identity);
  std::set<std::string> out;
  const std::regex rule("<(publish|subscribe)>([\\s\\S]*?)</\\1>");
  const std::regex topic("<topic>([^<]+)</topic>"), partition("<partition>([^<]+)</partition>");
  for (auto r = std::sregex_iterator(rules.begin(), rules.end(), rule); r != std::sregex_iterator();
       ++r) {
    const std::string body = (*r)[2];
    std::smatch p;
    const std::string part = std::regex_search(body, p, partition) ? p[1].str() : "";
    for (auto t = std::sregex_iterator(body.begin(), body.end(), topic);
         t != std::sregex_iterator(); ++t)
      out.insert((*r)[1].str() + " " + (*t)[1].str() + " [" + part + "]");
  }
  return out;
}

TEST(TopicTable, EveryTopicAndEndpointHasOneRow) {
  std::set<Topic> topics;
  std::set<std::string> names;
  for (const TopicRow& r : Topics()) {
    EXPECT_TRUE(topics.insert(r.topic).second);
    EXPECT_TRUE(names.insert(r.name).second) << r.name;
    EXPECT_EQ(&RowOf(r.topic), &r);
  }
  EXPECT_EQ(topics.size(), 6u);
  std::set<Endpoint> endpoints;
  for (const EndpointRow& e : Endpoints()) {
    EXPECT_TRUE(endpoints.insert(e.endpoint).second);
    EXPECT_EQ(&RowOf(e.endpoint), &e);
    // A writer of a topic nobody may write, or a reader of one nobody may read, is a table error.
    const TopicRow& t = RowOf(e.topic);
    EXPECT_NE(e.writer ? t.writers : t.readers, 0u) << e.profile;
    if (e.tracks_matches) {
      EXPECT_TRUE(e.writer && t.origin == Origin::kClock) << e.profile;
    }
  }
  EXPECT_EQ(endpoints.size(), static_cast<size_t>(Endpoint::kStationReader) + 1);
}

TEST(TopicTable, EveryProfileIsInTheQosFile) {
  const auto writers = QosProfiles("data_writer"), readers = QosProfiles("data_reader");
  ASSERT_FALSE(writers.empty());
  for (const EndpointRow& e : Endpoints())
    EXPECT_EQ((e.writer ? writers : readers).count(e.profile), 1u) << e.profile;
  // A shared-memory variant replaces a profile of the table, never names a new one.
  for (const auto* set : {&writers, &readers})
    for (const std::string& p : *set) {
      const std::string base =
          p.size() > 4 && p.substr(p.size() - 4) == "_shm" ? p.substr(0, p.size() - 4) : p;
      bool used = false;
      for (const EndpointRow& e : Endpoints()) used = used || base == e.profile;
      EXPECT_TRUE(used) << p << " is in qos.xml but no endpoint of the table uses it";
    }
}

TEST(TopicTable, NamesPerReceiverTopics) {
  EXPECT_EQ(TopicName(Topic::kTick), "wildfire/tick");
  EXPECT_EQ(TopicName(Topic::kRadio, 7), "wildfire/radio/uav_7");
  EXPECT_THROW(TopicName(Topic::kRadio), std::logic_error);
}

TEST(Permissions, EachIdentityIsGrantedItsTopicsOnly) {
  EXPECT_EQ(
      Grants("fire_server"),
      (std::set<std::string>{"publish wildfire/tick []", "publish wildfire/fire_tile []",
                             "publish wildfire/radio/uav_* []", "subscribe wildfire/station []",
                             "subscribe wildfire/uav_state [uav_*]"}));
  EXPECT_EQ(Grants("ground_station"),
            (std::set<std::string>{"publish wildfire/station []", "subscribe wildfire/tick []",
                                   "subscribe wildfire/fire_tile []",
                                   "subscribe wildfire/uav_state [uav_*]"}));
  // uav_3 writes only in its own partition and reads only its own radio.
  EXPECT_EQ(Grants("uav_3"),
            (std::set<std::string>{
                "publish wildfire/uav_state [uav_3]", "publish wildfire/peer_state [uav_3]",
                "subscribe wildfire/tick []", "subscribe wildfire/fire_tile []",
                "subscribe wildfire/radio/uav_3 []", "subscribe wildfire/uav_state [uav_*]",
                "subscribe wildfire/peer_state [uav_*]"}));
}

TEST(Permissions, ATopicIsInOneRulePerKind) {
  // Fast DDS 2.9.1 reads only the first rule naming a topic (dds/topics.cc).
  for (const std::string id : {"fire_server", "ground_station", "uav_0"}) {
    const std::string rules = PermissionRules(id);
    std::vector<std::string> each;  // one entry per <allow_rule>
    for (size_t at = rules.find("<allow_rule>"); at != std::string::npos;
         at = rules.find("<allow_rule>", at + 1))
      each.push_back(rules.substr(at, rules.find("</allow_rule>", at) - at));
    EXPECT_FALSE(each.empty());
    for (const TopicRow& r : Topics())
      for (const char* kind : {"<publish>", "<subscribe>"}) {
        int n = 0;
        for (const std::string& rule : each)
          n += rule.find(kind) != std::string::npos &&
               rule.find(std::string("<topic>") + r.name) != std::string::npos;
        EXPECT_LE(n, 1) << id << " " << r.name << " " << kind;
      }
  }
}

TEST(Permissions, RefusesAnUnknownIdentity) {
  for (const std::string bad : {"observer", "uav_", "uav_x", "uav_1234567", "", "fire_server "})
    EXPECT_THROW(PermissionRules(bad), std::invalid_argument) << "'" << bad << "'";
}

}  // namespace
}  // namespace wildfire
