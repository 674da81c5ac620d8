// io::Json: the strict parser refuses what RFC 8259 refuses (and says where), the
// writer's numbers read back exactly and NaN is null.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "biped/core/error.h"
#include "biped/io/json.h"

namespace biped::io {
namespace {

std::string errorOf(const std::string& text) {
  try {
    Json::parse(text, "in.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonParse, RefusesWhatIsNotJsonAndNamesSourceAndByte) {
  const std::vector<std::string> bad = {
      R"({"a": "x\qy"})",         // unknown escape
      R"({"a": "\u12"})",         // short \u
      R"({"a": "\uZZZZ"})",       // not hex
      R"({"a": "\uD800"})",       // lone high surrogate
      R"({"a": "\uDC00x"})",      // lone low surrogate
      R"({"a": inf})",            // not a JSON number
      R"({"a": -Infinity})",
      R"({"a": NaN})",
      R"({"a": 1e400})",          // out of double range
      R"({"a": 01})",             // leading zero
      R"({"a": .5})",
      R"({"a": +1})",
      R"({"a": 1,})",             // trailing comma
      R"([1, 2,])",
      R"({'a': 1})",              // single quotes
      R"({"a": 1} x)",            // trailing text
      R"({"a": 1} // c)",         // comments
      "{\"a\": \"tab\there\"}",   // raw control character in a string
      "{\"a\": \"\xff\"}",        // not UTF-8
      R"({"a": tru})",
      "",
  };
  for (const auto& text : bad) {
    const std::string e = errorOf(text);
    EXPECT_NE(e.find("in.json: invalid JSON"), std::string::npos) << text << " -> " << e;
    EXPECT_NE(e.find("at byte "), std::string::npos) << text << " -> " << e;
  }
  EXPECT_NE(errorOf(R"({"a": "x\qy"})").find("at byte 10"), std::string::npos) << errorOf(R"({"a": "x\qy"})");
}

TEST(JsonParse, RefusesDuplicateKeysAndDeepNesting) {
  EXPECT_EQ(errorOf(R"({"a": 1, "b": {"c": 1, "c": 2}})"), "in.json: invalid JSON: key 'c' appears twice");
  EXPECT_EQ(errorOf(std::string(101, '[') + std::string(101, ']')),
            "in.json: invalid JSON: nested deeper than 100 levels");
  EXPECT_EQ(errorOf(std::string(100, '[') + std::string(100, ']')), "");
}

TEST(JsonParse, ReadsValuesEscapesAndOrder) {
  const Json j = Json::parse(
      R"({"z": 1, "a": [true, false, null, -2.5e-3, 12345678901234],
          "s": "q\"\\\/\b\f\n\r\t\u00e9\ud83d\ude00", "o": {}})",
      "ok.json");
  ASSERT_TRUE(j.isObject());
  EXPECT_EQ(j.items()[0].first, "z");  // insertion order kept
  EXPECT_EQ(j.items()[1].first, "a");
  EXPECT_EQ(j["a"].size(), 5u);
  EXPECT_TRUE(j["a"][0].boolean());
  EXPECT_TRUE(j["a"][2].isNull());
  EXPECT_EQ(j["a"][3].number(), -2.5e-3);
  EXPECT_EQ(j["a"][4].number(), 12345678901234.0);
  EXPECT_EQ(j["s"].string(), "q\"\\/\b\f\n\r\t\xc3\xa9\xf0\x9f\x98\x80");
  EXPECT_EQ(j["o"].size(), 0u);
  EXPECT_THROW(j["missing"], InputError);
  EXPECT_THROW(j["z"].string(), InputError);
}

TEST(JsonDump, NumbersReadBackExactlyAndNaNIsNull) {
  Json j = Json::object();
  j.set("third", 1.0 / 3);
  j.set("tenth", 0.1);
  j.set("int", 200);
  j.set("big", 1e300);
  j.set("tiny", 5e-324);
  j.set("neg", -0.209);
  j.set("nan", NAN);
  j.set("inf", INFINITY);
  j.set("arr", Json::arrayOf(std::vector<double>{0.05, 0.05}));
  const std::string text = j.dump();
  EXPECT_NE(text.find("\"tenth\": 0.1,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"int\": 200,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"nan\": null,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"inf\": null,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"arr\": [0.05, 0.05]"), std::string::npos) << text;
  const Json back = Json::parse(text, "rt.json");
  for (const char* k : {"third", "tenth", "int", "big", "tiny", "neg"})
    EXPECT_EQ(back[k].number(), j[k].number()) << k;
  EXPECT_TRUE(back["nan"].isNull());

  std::mt19937_64 rng(5);
  Json a = Json::array();
  std::vector<double> vals;
  for (int i = 0; i < 20000; ++i) {
    double v;
    const uint64_t b = rng();
    std::memcpy(&v, &b, sizeof v);
    if (!std::isfinite(v)) continue;
    vals.push_back(v);
    a.push(v);
  }
  const Json ra = Json::parse(a.dump(0), "arr.json");
  ASSERT_EQ(ra.size(), vals.size());
  for (size_t i = 0; i < vals.size(); ++i) ASSERT_EQ(ra[i].number(), vals[i]) << i;
}

TEST(JsonDump, StringsAreEscapedAndInvalidUtf8IsReplaced) {
  Json j = Json::object();
  j.set("s", std::string("a\"b\\c\n\x01\xc3\xa9"));
  j.set("bad", std::string("x\xffy"));
  const std::string text = j.dump(0);
  EXPECT_EQ(text, "{\"s\":\"a\\\"b\\\\c\\n\\u0001\xc3\xa9\",\"bad\":\"x\xef\xbf\xbdy\"}");
  EXPECT_EQ(Json::parse(text, "s.json")["s"].string(), "a\"b\\c\n\x01\xc3\xa9");
}

}  // namespace
}  // namespace biped::io
