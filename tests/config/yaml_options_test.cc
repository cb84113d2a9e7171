#include "mmvo/config/yaml_options.h"

#include <gtest/gtest.h>

#include "common/test_support.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

struct Inner {
  double threshold = 0.5;
  void Visit(OptionVisitor& v) { v.Field("threshold", &threshold, "ratio", Range::Fraction()); }
};

struct Outer {
  int count = 3;
  bool enabled = false;
  std::string mode = "fast";
  std::vector<std::string> names{"a"};
  Inner inner;
  void Visit(OptionVisitor& v) {
    v.Field("count", &count, "count", Range::AtLeast(1));
    v.Field("enabled", &enabled, "flag");
    v.Field("mode", &mode, "mode", {"fast", "slow"});
    v.Field("names", &names, "names");
    v.Nested("inner", &inner);
  }
};

std::string ErrorOf(const std::string& yaml) {
  Outer o;
  try {
    ApplyYamlText(yaml, "test.yaml", VisitOf(&o));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlOptions, ReadsValuesAndKeepsDefaults) {
  Outer o;
  ApplyYamlText("count: 7\ninner:\n  threshold: 0.25\nnames: [x, y]\n", "t", VisitOf(&o));
  EXPECT_EQ(o.count, 7);
  EXPECT_DOUBLE_EQ(o.inner.threshold, 0.25);
  EXPECT_EQ(o.mode, "fast");
  EXPECT_EQ(o.names, (std::vector<std::string>{"x", "y"}));
}

TEST(YamlOptions, UnknownKeyIsAnErrorNamingThePath) {
  const std::string e = ErrorOf("inner:\n  treshold: 0.2\n");
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("inner.treshold"), std::string::npos) << e;
  EXPECT_NE(e.find("threshold"), std::string::npos) << e;  // lists the known keys
}

// Found by fuzzing (tests/fuzz/regressions/pipeline_config/non_scalar_key.yaml): a complex key
// (`? ...` or a flow map as key) escaped as yaml-cpp's conversion exception.
TEST(YamlOptions, NonScalarKeyIsAnErrorNamingTheLine) {
  const std::string e = ErrorOf("count: 3\ninner:\n  ? [a, b]\n  : 1\n");
  EXPECT_NE(e.find("test.yaml:3: inner: a key must be a plain name"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("{x: 1}: 2\n").find("test.yaml:1: a key must be a plain name"), std::string::npos);
}

TEST(YamlOptions, ADuplicateKeyIsAnErrorNamingFileLineAndTheFirst) {
  const std::string e = ErrorOf("count: 3\ninner:\n  threshold: 0.1\ncount: 4\n");
  EXPECT_NE(e.find("test.yaml:4: duplicate key 'count' (first at line 1)"), std::string::npos) << e;
  const std::string nested = ErrorOf("inner:\n  threshold: 0.1\n  threshold: 0.2\n");
  EXPECT_NE(nested.find("test.yaml:3: duplicate key 'inner.threshold' (first at line 2)"), std::string::npos) << nested;
}

TEST(YamlOptions, AConfigurationFileThatIsADirectoryIsRefusedAsSuch) {
  Outer o;
  const std::string dir = test::MakeTempDir("yaml");
  try {
    ApplyYamlFile(dir, VisitOf(&o));
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("configuration file is a directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ApplyYamlFile("/dev/zero", VisitOf(&o)), IoError);
}

TEST(YamlOptions, BadValuesNameTheKey) {
  EXPECT_NE(ErrorOf("count: 0\n").find("count: must be >= 1"), std::string::npos);
  EXPECT_NE(ErrorOf("count: 2.5\n").find("count: must be an integer"), std::string::npos);
  EXPECT_NE(ErrorOf("count: many\n").find("count: must be a number"), std::string::npos);
  EXPECT_NE(ErrorOf("inner:\n  threshold: 1.5\n").find("inner.threshold: must be in [0, 1]"), std::string::npos);
  EXPECT_NE(ErrorOf("enabled: maybe\n").find("enabled: must be true or false"), std::string::npos);
  EXPECT_NE(ErrorOf("mode: medium\n").find("valid values: fast, slow"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: 3\n").find("inner: must be a map"), std::string::npos);
  EXPECT_NE(ErrorOf("count: [1\n").find("not valid YAML"), std::string::npos);
}

TEST(YamlOptions, DumpRoundTrips) {
  Outer a;
  a.count = 11;
  a.inner.threshold = 0.125;
  a.mode = "slow";
  const std::string text = DumpYaml(VisitOf(&a));
  Outer b;
  ApplyYamlText(text, "dump", VisitOf(&b));
  EXPECT_EQ(b.count, 11);
  EXPECT_DOUBLE_EQ(b.inner.threshold, 0.125);
  EXPECT_EQ(b.mode, "slow");
}

TEST(YamlOptions, CheckRangesCatchesProgrammaticValues) {
  Outer o;
  o.inner.threshold = -1;
  EXPECT_THROW(CheckRanges(VisitOf(&o)), ConfigError);
}

}  // namespace
}  // namespace mmvo
