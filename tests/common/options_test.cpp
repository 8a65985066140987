// Options schema (vantage/common/options.h) and enum name tables (vantage/common/enum_names.h).
#include "vantage/common/options.h"

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <numbers>

#include "vantage/common/enum_names.h"

namespace vantage {
namespace {

enum class Fruit { kApple, kPear, kFig };
constexpr std::array<EnumName<Fruit>, 3> EnumNames(Fruit) {
  return {{{Fruit::kApple, "apple"}, {Fruit::kPear, "pear"}, {Fruit::kFig, "fig"}}};
}

struct Inner {
  double angle = 0.5;  // [rad]
  Fruit fruit = Fruit::kPear;
};

struct Outer {
  double weight = 0.25;
  int steps = 10;
  std::uint64_t seed = 3;
  bool on = false;
  double limit = std::numeric_limits<double>::infinity();
  std::string name = "x";
  Inner inner;
};

constexpr double kDegToRad = std::numbers::pi / 180.0;

const OptionSchema<Outer>& Schema() {
  static const OptionSchema<Inner> inner =
      OptionSchema<Inner>()
          .Add({.key = "in.angle_deg", .unit = "deg", .doc = "an angle", .lo = 0.0, .hi = 90.0,
                .scale = kDegToRad},
               &Inner::angle)
          .Add({.key = "in.fruit", .doc = "a fruit"}, &Inner::fruit);
  static const OptionSchema<Outer> s =
      OptionSchema<Outer>()
          .Add({.key = "weight", .unit = "m", .doc = "a weight", .lo = 0.0}, &Outer::weight)
          .Add({.key = "steps", .doc = "steps", .lo = 1, .hi = 100}, &Outer::steps)
          .Add({.key = "seed", .doc = "seed"}, &Outer::seed)
          .Add({.key = "on", .doc = "switch"}, &Outer::on)
          .Add({.key = "limit_deg", .unit = "deg", .doc = "0 = unlimited", .lo = 0.0,
                .scale = kDegToRad, .zero_is_unlimited = true},
               &Outer::limit)
          .AddChoice({.key = "name", .doc = "a name"}, &Outer::name, {"x", "y"})
          .Include(&Outer::inner, inner);
  return s;
}

TEST(EnumNames, NameParseAndListFromOneTable) {
  for (Fruit f : {Fruit::kApple, Fruit::kPear, Fruit::kFig}) {
    EXPECT_EQ(Parse<Fruit>(Name(f)), f);
  }
  EXPECT_EQ(Name(Fruit::kFig), "fig");
  EXPECT_EQ(Name(static_cast<Fruit>(7)), "?");
  EXPECT_FALSE(Parse<Fruit>("Fig").has_value()) << "exact match only";
  EXPECT_FALSE(Parse<Fruit>("").has_value());
  EXPECT_EQ(NameList<Fruit>(), "apple, pear, fig");
  EXPECT_EQ(NameList<Fruit>("|"), "apple|pear|fig");
}

TEST(OptionSchema, AbsentKeysKeepTheDefaults) {
  const std::map<std::string, std::string> none;
  const MapOptionSource src(none, "test");
  Outer o;
  ASSERT_TRUE(Schema().Read(src, &o).ok());
  const Outer d;
  EXPECT_EQ(o.weight, d.weight);
  EXPECT_EQ(o.steps, d.steps);
  EXPECT_EQ(o.inner.angle, d.inner.angle);
  EXPECT_EQ(o.inner.fruit, d.inner.fruit);
  EXPECT_TRUE(src.CheckAllUsed().ok());
}

TEST(OptionSchema, ReadsEveryTypeExactly) {
  const std::map<std::string, std::string> v = {
      {"weight", "0.1"}, {"steps", "100"},         {"seed", "18446744073709551615"},
      {"on", "true"},    {"limit_deg", "12.3456789"}, {"name", "y"},
      {"in.angle_deg", "20"}, {"in.fruit", "fig"}};
  const MapOptionSource src(v, "test");
  Outer o;
  const Status st = Schema().Read(src, &o);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(o.weight, 0.1);  // the literal's double: no text round trip in between
  EXPECT_EQ(o.steps, 100);
  EXPECT_EQ(o.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_TRUE(o.on);
  EXPECT_EQ(o.limit, 12.3456789 * kDegToRad) << "all digits kept (std::to_string kept 6)";
  EXPECT_EQ(o.name, "y");
  EXPECT_EQ(o.inner.angle, 20.0 * kDegToRad);
  EXPECT_EQ(o.inner.fruit, Fruit::kFig);
  EXPECT_TRUE(src.CheckAllUsed().ok());
}

TEST(OptionSchema, ZeroMeansUnlimited) {
  const std::map<std::string, std::string> v = {{"limit_deg", "0"}};
  Outer o;
  o.limit = 1.0;
  ASSERT_TRUE(Schema().Read(MapOptionSource(v, "t"), &o).ok());
  EXPECT_EQ(o.limit, std::numeric_limits<double>::infinity());
}

TEST(OptionSchema, ErrorsNameKeyWhereAndProblem) {
  const struct {
    const char* key;
    const char* value;
    const char* message;
  } cases[] = {
      {"steps", "101", "cfg.yaml:3: key 'steps': 101 is out of range [1, 100]"},
      {"steps", "2.5", "cfg.yaml:3: key 'steps': expected an integer, got '2.5'"},
      {"seed", "-1", "cfg.yaml:3: key 'seed': expected a non-negative integer, got '-1'"},
      {"weight", "-0.5", "cfg.yaml:3: key 'weight': -0.5 is out of range [0, inf]"},
      {"weight", "abc", "cfg.yaml:3: key 'weight': expected a real number, got 'abc'"},
      {"weight", "nan", "cfg.yaml:3: key 'weight': expected a real number, got 'nan'"},
      {"on", "yes", "cfg.yaml:3: key 'on': expected a boolean, got 'yes'"},
      {"name", "z", "cfg.yaml:3: key 'name': 'z' is not one of: x, y"},
      {"in.fruit", "plum", "cfg.yaml:3: key 'in.fruit': 'plum' is not one of: apple, pear, fig"},
      {"in.angle_deg", "91", "cfg.yaml:3: key 'in.angle_deg': 91 is out of range [0, 90]"},
  };
  for (const auto& c : cases) {
    const std::map<std::string, std::string> v = {{c.key, c.value}};
    Outer o;
    const Status st = Schema().Read(MapOptionSource(v, "cfg.yaml:3"), &o);
    ASSERT_FALSE(st.ok()) << c.key << "=" << c.value;
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(st.message(), c.message);
  }
}

// Open ends exclude their bound, for reals and integers, and show as such in messages and
// in Describe().
TEST(OptionSchema, OpenBoundsExcludeTheBound) {
  struct Open {
    double width = 1.0;
    int count = 2;
  };
  const OptionSchema<Open> schema =
      OptionSchema<Open>()
          .Add({.key = "width", .doc = "> 0", .lo = 0.0, .lo_open = true}, &Open::width)
          .Add({.key = "count", .doc = "in [0, 10)", .lo = 0, .hi = 10, .hi_open = true},
               &Open::count);
  const struct {
    const char* key;
    const char* value;
    const char* message;  // empty: accepted
  } cases[] = {
      {"width", "0", "t: key 'width': 0 is out of range (0, inf]"},
      {"width", "-1", "t: key 'width': -1 is out of range (0, inf]"},
      {"width", "1e-300", ""},
      {"count", "10", "t: key 'count': 10 is out of range [0, 10)"},
      {"count", "0", ""},
      {"count", "9", ""},
  };
  for (const auto& c : cases) {
    const std::map<std::string, std::string> v = {{c.key, c.value}};
    Open o;
    const Status st = schema.Read(MapOptionSource(v, "t"), &o);
    EXPECT_EQ(st.message(), c.message) << c.key << "=" << c.value;
  }
  const std::vector<OptionInfo> info = schema.Describe();
  EXPECT_EQ(info[0].range, "(0, inf]");
  EXPECT_EQ(info[1].range, "[0, 10)");
}

TEST(OptionSchema, UnknownKeysOfAMapAreRejected) {
  const std::map<std::string, std::string> v = {{"steps", "5"}, {"stpes", "6"}};
  const MapOptionSource src(v, "--set");
  Outer o;
  ASSERT_TRUE(Schema().Read(src, &o).ok());
  const Status st = src.CheckAllUsed();
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("--set: unknown key 'stpes' (valid: "), std::string::npos)
      << st.message();
  EXPECT_NE(st.message().find("steps"), std::string::npos);
}

TEST(OptionSchema, PrefixedSourceReadsUnderAPrefix) {
  const std::map<std::string, std::string> v = {{"solver.gd_steps", "7"}};
  const MapOptionSource base(v, "--set");
  const PrefixedOptionSource src(base, "solver.gd_");
  Outer o;
  ASSERT_TRUE(Schema().Read(src, &o).ok());
  EXPECT_EQ(o.steps, 7);
  EXPECT_TRUE(base.CheckAllUsed().ok()) << "the prefixed keys count as read";
  const std::map<std::string, std::string> bad = {{"solver.gd_steps", "0"}};
  const MapOptionSource bad_base(bad, "--set");
  const Status st = Schema().Read(PrefixedOptionSource(bad_base, "solver.gd_"), &o);
  EXPECT_EQ(st.message(), "--set: key 'solver.gd_steps': 0 is out of range [1, 100]");
}

TEST(OptionSchema, DescribeShowsDefaultsAsWritten) {
  const std::vector<OptionInfo> info = Schema().Describe("p.");
  ASSERT_EQ(info.size(), 8u);
  EXPECT_EQ(info[0].key, "p.weight");
  EXPECT_EQ(info[0].type, OptionType::kReal);
  EXPECT_EQ(info[0].default_text, "0.25");
  EXPECT_EQ(info[0].range, "[0, inf]");
  EXPECT_EQ(info[0].unit, "m");
  EXPECT_EQ(info[1].default_text, "10");
  EXPECT_EQ(info[1].range, "[1, 100]");
  EXPECT_EQ(info[1].type, OptionType::kInt);
  EXPECT_EQ(info[3].default_text, "false");
  EXPECT_EQ(info[4].default_text, "0") << "unlimited shows as its spelling, 0";
  EXPECT_EQ(info[5].choices, "x | y");
  EXPECT_EQ(info[6].key, "p.in.angle_deg");
  // 0.5 rad in degrees: 28.6478897565... (12 significant digits).
  EXPECT_EQ(info[6].default_text, "28.6478897565");
  EXPECT_EQ(info[7].choices, "apple | pear | fig");
  EXPECT_EQ(info[7].default_text, "pear");
  EXPECT_EQ(info[7].type, OptionType::kString);
}

}  // namespace
}  // namespace vantage

namespace vantage {
namespace {

struct Limits {
  double min = 0.0;  // [rad]
  double max = 1.0;  // [rad]
  double step = 0.1;
};
struct Holder {
  Limits limits;
};

const OptionSchema<Holder>& LimitsSchema() {
  static const OptionSchema<Limits> limits =
      OptionSchema<Limits>()
          .Add({.key = "lim.min_deg", .unit = "deg", .doc = "lower", .scale = kDegToRad}, &Limits::min)
          .Add({.key = "lim.max_deg", .unit = "deg", .doc = "upper", .scale = kDegToRad}, &Limits::max)
          .Add({.key = "lim.step", .doc = "a step", .lo = 0.0, .lo_open = true}, &Limits::step)
          .Require({"lim.min_deg", "lim.max_deg"}, "min <= max",
                   [](const Limits& l) { return l.min <= l.max; });
  static const OptionSchema<Holder> s = OptionSchema<Holder>().Include(&Holder::limits, limits);
  return s;
}

TEST(OptionSchema, OpenLowerBoundExcludesItsValue) {
  std::map<std::string, std::string> zero = {{"lim.step", "0"}};
  Holder h;
  const Status st = LimitsSchema().Read(MapOptionSource(zero, "t.yaml:3"), &h);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "t.yaml:3: key 'lim.step': 0 is out of range (0, inf]");
  std::map<std::string, std::string> small = {{"lim.step", "1e-9"}};
  ASSERT_TRUE(LimitsSchema().Read(MapOptionSource(small, "t.yaml:3"), &h).ok());
  EXPECT_EQ(h.limits.step, 1e-9);
  const std::vector<OptionInfo> info = LimitsSchema().Describe();
  ASSERT_EQ(info.size(), 3u);
  EXPECT_EQ(info[2].range, "(0, inf]");
}

TEST(OptionSchema, RequirementNamesItsKeysValuesAndWhereSet) {
  // Included with its fields; the message shows the values as written (degrees) and the place
  // of the last key the source sets.
  std::map<std::string, std::string> crossed = {{"lim.min_deg", "30"}, {"lim.max_deg", "10"}};
  Holder h;
  const Status st = LimitsSchema().Read(MapOptionSource(crossed, "--set"), &h);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "--set: keys 'lim.min_deg' = 30, 'lim.max_deg' = 10: min <= max");
  // One key set, crossing the other's default (1 rad = 57.3°): the message still names both.
  std::map<std::string, std::string> one = {{"lim.min_deg", "60"}};
  Holder fresh;
  const Status st1 = LimitsSchema().Read(MapOptionSource(one, "a.yaml:9"), &fresh);
  ASSERT_FALSE(st1.ok());
  EXPECT_NE(st1.message().find("a.yaml:9: keys 'lim.min_deg' = 60, 'lim.max_deg' = 57.2957795131"),
            std::string::npos)
      << st1.message();
  // A valid pair passes and is stored in radians.
  std::map<std::string, std::string> ok = {{"lim.min_deg", "-10"}, {"lim.max_deg", "10"}};
  ASSERT_TRUE(LimitsSchema().Read(MapOptionSource(ok, "--set"), &h).ok());
  EXPECT_NEAR(h.limits.max, 10 * kDegToRad, 1e-15);
}

// Check(): a struct filled in C++ against the same declarations (what IsValid calls).
TEST(OptionSchema, CheckValidatesMembersInTheKeysUnits) {
  std::string error;
  Outer o;
  EXPECT_TRUE(Schema().Check(o, &error)) << error;  // the defaults, +inf limit included
  o.steps = 0;
  EXPECT_FALSE(Schema().Check(o, &error));
  EXPECT_EQ(error, "key 'steps' = 0 is out of range [1, 100]");
  o = {};
  o.weight = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Schema().Check(o, nullptr));  // a null error is allowed
  EXPECT_FALSE(Schema().Check(o, &error));
  EXPECT_EQ(error, "key 'weight' = nan must be finite");
  o = {};
  o.weight = std::numeric_limits<double>::infinity();  // no infinity_ok: rejected
  EXPECT_FALSE(Schema().Check(o, &error));
  // Scaled members are checked in the key's unit: 91° > 90°, while exactly π/2 is inside.
  o = {};
  o.inner.angle = 91.0 * kDegToRad;
  EXPECT_FALSE(Schema().Check(o, &error));
  EXPECT_EQ(error, "key 'in.angle_deg' = 91 is out of range [0, 90]");
  o.inner.angle = std::numbers::pi / 2;
  EXPECT_TRUE(Schema().Check(o, &error)) << error;
  // A choice outside its list.
  o = {};
  o.name = "z";
  EXPECT_FALSE(Schema().Check(o, &error));
  EXPECT_EQ(error, "key 'name' = z is not one of: x, y");
}

TEST(OptionSchema, CheckAppliesRequirementsAndOpenBounds) {
  std::string error;
  Holder h;
  h.limits.min = 0.5;
  h.limits.max = 0.2;
  EXPECT_FALSE(LimitsSchema().Check(h, &error));
  EXPECT_EQ(error, "keys 'lim.min_deg' = 28.6478897565, 'lim.max_deg' = 11.4591559026: min <= max");
  h = {};
  h.limits.step = 0.0;  // (0, inf]: the open end takes no slack
  EXPECT_FALSE(LimitsSchema().Check(h, &error));
  EXPECT_EQ(error, "key 'lim.step' = 0 is out of range (0, inf]");
}

TEST(OptionSchema, IncludeWithAPrefixRenamesKeysAndRequirements) {
  static const OptionSchema<Limits> bare =
      OptionSchema<Limits>()
          .Add({.key = "min", .doc = "lower"}, &Limits::min)
          .Add({.key = "max", .doc = "upper"}, &Limits::max)
          .Require({"min", "max"}, "min <= max", [](const Limits& l) { return l.min <= l.max; })
          .Require({}, "step must be positive", [](const Limits& l) { return l.step > 0.0; });
  static const OptionSchema<Holder> prefixed =
      OptionSchema<Holder>().Include(&Holder::limits, bare, "planner.");
  std::map<std::string, std::string> crossed = {{"planner.min", "3"}, {"planner.max", "1"}};
  Holder h;
  const Status st = prefixed.Read(MapOptionSource(crossed, "--set"), &h);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "--set: keys 'planner.min' = 3, 'planner.max' = 1: min <= max");
  ASSERT_EQ(prefixed.Describe().size(), 2u);
  EXPECT_EQ(prefixed.Describe()[0].key, "planner.min");
  // A requirement without keys: its message is the rule.
  Holder bad;
  bad.limits.step = -1.0;
  std::string error;
  EXPECT_FALSE(prefixed.Check(bad, &error));
  EXPECT_EQ(error, "step must be positive");
}

}  // namespace
}  // namespace vantage
