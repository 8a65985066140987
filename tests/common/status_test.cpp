#include "vantage/common/status.h"

#include <gtest/gtest.h>

namespace vantage {
namespace {

TEST(Status, DefaultIsOk) {
  Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.ToString(), "OK");
}

TEST(Status, CarriesCodeAndMessage) {
  Status s = Status::ParseError("traj.txt:12: expected 8 fields, got 7");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kParseError);
  EXPECT_EQ(s.ToString(), "PARSE_ERROR: traj.txt:12: expected 8 fields, got 7");
}

TEST(StatusOr, HoldsValueOrError) {
  StatusOr<int> v = 42;
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(*v, 42);
  StatusOr<int> e = Status::NotFound("id 7");
  EXPECT_FALSE(e.ok());
  EXPECT_EQ(e.status().code(), StatusCode::kNotFound);
}

TEST(StatusOr, OkStatusWithoutValueBecomesInternalError) {
  StatusOr<int> e = Status::Ok();
  EXPECT_FALSE(e.ok());
  EXPECT_EQ(e.status().code(), StatusCode::kInternal);
}

Status FailsAt(int i) {
  if (i == 3) return Status::InvalidArgument("three");
  return Status::Ok();
}
Status Loop() {
  for (int i = 0; i < 5; ++i) VANTAGE_RETURN_IF_ERROR(FailsAt(i));
  return Status::Ok();
}
TEST(Status, ReturnIfErrorPropagates) { EXPECT_EQ(Loop().message(), "three"); }

}  // namespace
}  // namespace vantage
