// docs/options.md is made from the declared tables; it must say what they say.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "experiments/options_reference.hpp"

namespace magnav {
namespace {

TEST(Docs, OptionTablesAreTheDeclaredTables) {
  std::ifstream in(std::string(MAGNAV_SOURCE_DIR) + "/docs/options.md", std::ios::binary);
  ASSERT_TRUE(in) << "docs/options.md is missing";
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_TRUE(text.str() == options_reference_markdown())
      << "docs/options.md differs from the declared tables: run `build/magnav options > docs/options.md`";
}

}  // namespace
}  // namespace magnav
