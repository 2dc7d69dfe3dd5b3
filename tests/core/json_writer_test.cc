// JsonWriter (run.json manifests): its text is valid JSON (checked by a strict parser below) with
// the nesting, keys and values written; strings are escaped and non-finite numbers become null.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/json_writer.h"

using namespace airgrain;

namespace {
// A strict RFC 8259 parser, small enough to read: throws on anything that is not JSON.
struct Json {
  enum Type { null, boolean, number, string, array, object } type = null;
  bool b = false;
  double num = 0;
  std::string str;
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json>> members; // in document order
  const Json& operator[](const std::string& key) const {
    for (const auto& m : members)
      if (m.first == key) return m.second;
    throw std::out_of_range("no key " + key);
  }
};

class Parser {
public:
  explicit Parser(const std::string& s) : s_(s) {}
  Json document() {
    Json j = value();
    ws();
    if (p_ != s_.size()) fail("trailing text");
    return j;
  }

private:
  [[noreturn]] void fail(const std::string& why) {
    throw std::runtime_error(why + " at offset " + std::to_string(p_));
  }
  void ws() {
    while (p_ < s_.size() && (s_[p_] == ' ' || s_[p_] == '\n' || s_[p_] == '\t' || s_[p_] == '\r'))
      ++p_;
  }
  char peek() { return p_ < s_.size() ? s_[p_] : '\0'; }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++p_;
  }
  bool literal(const char* w) {
    const std::string word(w);
    if (s_.compare(p_, word.size(), word) != 0) return false;
    p_ += word.size();
    return true;
  }
  Json value() {
    ws();
    Json j;
    const char c = peek();
    if (c == '{') {
      j.type = Json::object;
      ++p_;
      ws();
      if (peek() == '}') {
        ++p_;
        return j;
      }
      for (;;) {
        ws();
        std::string k = string_body();
        ws();
        expect(':');
        Json v = value();
        j.members.emplace_back(std::move(k), std::move(v));
        ws();
        if (peek() == ',') ++p_;
        else {
          expect('}');
          return j;
        }
      }
    }
    if (c == '[') {
      j.type = Json::array;
      ++p_;
      ws();
      if (peek() == ']') {
        ++p_;
        return j;
      }
      for (;;) {
        j.items.push_back(value());
        ws();
        if (peek() == ',') ++p_;
        else {
          expect(']');
          return j;
        }
      }
    }
    if (c == '"') {
      j.type = Json::string;
      j.str = string_body();
      return j;
    }
    if (literal("true")) {
      j.type = Json::boolean;
      j.b = true;
      return j;
    }
    if (literal("false")) {
      j.type = Json::boolean;
      return j;
    }
    if (literal("null")) return j;
    // number: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
    const std::size_t start = p_;
    auto digits = [&] {
      const std::size_t d = p_;
      while (std::isdigit(static_cast<unsigned char>(peek()))) ++p_;
      if (p_ == d) fail("digit expected");
    };
    if (peek() == '-') ++p_;
    if (peek() == '0') ++p_;
    else digits();
    if (peek() == '.') {
      ++p_;
      digits();
    }
    if (peek() == 'e' || peek() == 'E') {
      ++p_;
      if (peek() == '+' || peek() == '-') ++p_;
      digits();
    }
    j.type = Json::number;
    j.num = std::strtod(s_.substr(start, p_ - start).c_str(), nullptr);
    return j;
  }
  std::string string_body() {
    expect('"');
    std::string r;
    for (;;) {
      if (p_ >= s_.size()) fail("unterminated string");
      const char c = s_[p_++];
      if (c == '"') return r;
      if (static_cast<unsigned char>(c) < 0x20) fail("raw control character in string");
      if (c != '\\') {
        r += c;
        continue;
      }
      const char e = s_[p_++];
      switch (e) {
      case '"': r += '"'; break;
      case '\\': r += '\\'; break;
      case '/': r += '/'; break;
      case 'b': r += '\b'; break;
      case 'f': r += '\f'; break;
      case 'n': r += '\n'; break;
      case 'r': r += '\r'; break;
      case 't': r += '\t'; break;
      case 'u': {
        const long code = std::strtol(s_.substr(p_, 4).c_str(), nullptr, 16);
        for (int k = 0; k < 4; ++k)
          if (!std::isxdigit(static_cast<unsigned char>(peek()))) fail("bad \\u escape");
          else ++p_;
        if (code >= 0x80) fail("test parser handles ASCII escapes only");
        r += char(code);
        break;
      }
      default: fail("bad escape");
      }
    }
  }
  const std::string& s_;
  std::size_t p_ = 0;
};

Json parse(const std::string& s) { return Parser(s).document(); }
} // namespace

TEST(JsonParserForTests, RejectsInvalidJson) {
  for (const char* bad : {"{\"a\": 1,}", "[1 2]", "{\"a\" 1}", "\"a\nb\"", "nan", "{\"a\": 1}}",
                          "[01]", "{a: 1}", "\"\\x\""})
    EXPECT_THROW(parse(bad), std::runtime_error) << bad;
}

TEST(JsonWriter, NestedObjectsAndArrays) {
  JsonWriter w;
  w.begin_object()
      .value("version", "1.2.3")
      .value("steps", 123456789012LL)
      .value("particles", 42)
      .value("done", true)
      .value("restarted", false)
      .value("dt", 2.5e-7)
      .begin_object("effects")
      .value("gravity", 0.125)
      .begin_array("list")
      .value("", "contacts")
      .value("", 1.5)
      .begin_object()
      .value("name", "air")
      .end_object()
      .begin_array()
      .end_array()
      .end_array()
      .end_object()
      .begin_object("empty")
      .end_object()
      .begin_array("numbers")
      .value("", 1)
      .value("", -2)
      .end_array()
      .end_object();
  Json j;
  ASSERT_NO_THROW(j = parse(w.str())) << w.str();
  ASSERT_EQ(j.type, Json::object);
  ASSERT_EQ(j.members.size(), 9u);
  EXPECT_EQ(j.members[0].first, "version") << "keys keep their order";
  EXPECT_EQ(j["version"].str, "1.2.3");
  EXPECT_EQ(j["steps"].num, 123456789012.0);
  EXPECT_EQ(j["particles"].num, 42.0);
  EXPECT_TRUE(j["done"].b);
  EXPECT_EQ(j["restarted"].type, Json::boolean);
  EXPECT_FALSE(j["restarted"].b);
  EXPECT_EQ(j["dt"].num, 2.5e-7);
  const Json& eff = j["effects"];
  EXPECT_EQ(eff["gravity"].num, 0.125);
  const Json& list = eff["list"];
  ASSERT_EQ(list.type, Json::array);
  ASSERT_EQ(list.items.size(), 4u);
  EXPECT_EQ(list.items[0].str, "contacts");
  EXPECT_EQ(list.items[1].num, 1.5);
  EXPECT_EQ(list.items[2]["name"].str, "air");
  EXPECT_EQ(list.items[3].type, Json::array);
  EXPECT_TRUE(list.items[3].items.empty());
  EXPECT_EQ(j["empty"].type, Json::object);
  EXPECT_TRUE(j["empty"].members.empty());
  ASSERT_EQ(j["numbers"].items.size(), 2u);
  EXPECT_EQ(j["numbers"].items[1].num, -2.0);
  EXPECT_EQ(w.str().back(), '\n') << "a finished document ends its line";
}

TEST(JsonWriter, EscapesQuotesBackslashesAndControlCharacters) {
  const std::string nasty = "say \"hi\"\\ line1\nline2\ttab\r\x01\x1f end";
  JsonWriter w;
  w.begin_object().value(nasty, nasty).end_object();
  Json j;
  ASSERT_NO_THROW(j = parse(w.str())) << w.str();
  ASSERT_EQ(j.members.size(), 1u);
  EXPECT_EQ(j.members[0].first, nasty) << "keys are escaped too";
  EXPECT_EQ(j.members[0].second.str, nasty);
  EXPECT_EQ(JsonWriter::escape("a\"b\nc"), "a\\\"b\\nc");
  EXPECT_EQ(JsonWriter::escape("\x01"), "\\u0001");
  EXPECT_EQ(JsonWriter::escape("ümlaut"), "ümlaut") << "UTF-8 passes through";
}

TEST(JsonWriter, NonFiniteNumbersBecomeNull) {
  JsonWriter w;
  w.begin_object()
      .value("nan", std::numeric_limits<double>::quiet_NaN())
      .value("inf", std::numeric_limits<double>::infinity())
      .value("minus_inf", -std::numeric_limits<double>::infinity())
      .value("finite", -0.5)
      .end_object();
  Json j;
  ASSERT_NO_THROW(j = parse(w.str())) << w.str();
  EXPECT_EQ(j["nan"].type, Json::null);
  EXPECT_EQ(j["inf"].type, Json::null);
  EXPECT_EQ(j["minus_inf"].type, Json::null);
  EXPECT_EQ(j["finite"].num, -0.5);
}

TEST(JsonWriter, DoublesKeepTenSignificantDigits) {
  // run.json reports figures; 10 digits is the documented precision of %.10g.
  JsonWriter w;
  w.begin_object().value("x", 1.0 / 3.0).value("big", 6.02214076e23).end_object();
  const Json j = parse(w.str());
  EXPECT_NEAR(j["x"].num, 1.0 / 3.0, 5e-11);
  EXPECT_NEAR(j["big"].num, 6.02214076e23, 6.02214076e23 * 5e-10);
}

TEST(JsonWriter, RawJsonIsEmbedded) {
  JsonWriter w;
  w.begin_object()
      .raw("parameters", "{\n  \"cell\": {\"frequency\": \"30\"}\n}\n\n")
      .value("after", 1)
      .end_object();
  Json j;
  ASSERT_NO_THROW(j = parse(w.str())) << w.str();
  EXPECT_EQ(j["parameters"]["cell"]["frequency"].str, "30");
  EXPECT_EQ(j["after"].num, 1.0);
}
