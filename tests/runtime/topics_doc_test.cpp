// The topic table exists once in code; docs/topics.md must show the same rows.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "coflow/dds/topics.hpp"

TEST(TopicsDoc, EveryTopicOfTheTableIsDocumentedWithItsTypeAndClass) {
  std::ifstream in(std::string(COFLOW_SOURCE_DIR) + "/docs/topics.md");
  ASSERT_TRUE(in) << "docs/topics.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  for (const auto& t : coflow::dds::kAllTopics) {
    std::ostringstream row;
    // A per-instance topic is one DDS topic per agent (or body): "<name>/<id>".
    row << "| `" << t.name << (t.per_instance ? "/<id>" : "") << "` | `" << t.type_name << "` | "
        << coflow::dds::to_string(t.qos) << " | " << t.period_s << " | " << t.route << " |";
    EXPECT_NE(doc.find(row.str()), std::string::npos) << "missing or different row: " << row.str();
  }
}
