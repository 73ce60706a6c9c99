// docs/reference.md is the output of `slosh schema`: a parameter added or changed in a schema
// without regenerating the reference fails here.
#include <gtest/gtest.h>

#include "test_support.hpp"

TEST(ReferenceDoc, MatchesSloshSchema) {
  slosh::test::TempDir dir("reference");
  const auto r = slosh::test::run_process({SLOSH_BINARY, "schema"}, dir / "schema");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = slosh::test::read_text(slosh::test::source_path("docs/reference.md"));
  EXPECT_EQ(r.out, doc) << "docs/reference.md is stale: regenerate it with\n"
                           "  build/tools/slosh schema > docs/reference.md";
}
