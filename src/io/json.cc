#include "biped/io/json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "biped/io/csv.h"
#include "biped/io/error.h"

namespace biped::io {

Json& Json::set(const std::string& key, Json value) {
  if (type_ == Type::kNull) type_ = Type::kObject;
  if (type_ != Type::kObject) throw std::logic_error("Json::set on a non-object");
  for (auto& kv : object_)
    if (kv.first == key) { kv.second = std::move(value); return kv.second; }
  object_.emplace_back(key, std::move(value));
  return object_.back().second;
}

const Json& Json::operator[](const std::string& key) const {
  for (auto& kv : object_)
    if (kv.first == key) return kv.second;
  throw InputError("JSON: missing key '" + key + "'");
}

bool Json::has(const std::string& key) const {
  for (auto& kv : object_)
    if (kv.first == key) return true;
  return false;
}

Json& Json::push(Json value) {
  if (type_ == Type::kNull) type_ = Type::kArray;
  if (type_ != Type::kArray) throw std::logic_error("Json::push on a non-array");
  array_.push_back(std::move(value));
  return array_.back();
}

double Json::number() const {
  if (type_ != Type::kNumber) throw InputError("JSON: expected a number");
  return number_;
}
bool Json::boolean() const {
  if (type_ != Type::kBool) throw InputError("JSON: expected true or false");
  return bool_;
}
const std::string& Json::string() const {
  if (type_ != Type::kString) throw InputError("JSON: expected a string");
  return string_;
}

namespace {
void escapeTo(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}
}  // namespace

void Json::dumpTo(std::string& out, int indent, int level) const {
  const std::string nl = indent ? "\n" : "";
  const std::string pad(static_cast<size_t>(indent * (level + 1)), ' ');
  const std::string padEnd(static_cast<size_t>(indent * level), ' ');
  switch (type_) {
    case Type::kNull: out += "null"; break;
    case Type::kBool: out += bool_ ? "true" : "false"; break;
    case Type::kNumber:
      if (!std::isfinite(number_)) out += "null";
      else if (number_ == std::floor(number_) && std::fabs(number_) < 1e15)
        out += std::to_string(static_cast<long long>(number_));
      else out += formatDouble(number_);
      break;
    case Type::kString: escapeTo(out, string_); break;
    case Type::kArray: {
      if (array_.empty()) { out += "[]"; break; }
      bool scalars = true;
      for (auto& v : array_) scalars = scalars && !(v.isArray() || v.isObject());
      out += '[';
      for (size_t i = 0; i < array_.size(); ++i) {
        if (i) out += scalars ? ", " : ",";
        if (!scalars) out += nl + pad;
        array_[i].dumpTo(out, indent, level + 1);
      }
      if (!scalars) out += nl + padEnd;
      out += ']';
      break;
    }
    case Type::kObject: {
      if (object_.empty()) { out += "{}"; break; }
      out += '{';
      for (size_t i = 0; i < object_.size(); ++i) {
        if (i) out += ',';
        out += nl + pad;
        escapeTo(out, object_[i].first);
        out += indent ? ": " : ":";
        object_[i].second.dumpTo(out, indent, level + 1);
      }
      out += nl + padEnd + '}';
      break;
    }
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  dumpTo(out, indent, 0);
  if (indent) out += '\n';
  return out;
}

namespace {
struct Parser {
  const std::string& s;
  const std::string& source;
  size_t i = 0;
  [[noreturn]] void fail(const std::string& what) {
    throw InputError(source + ": invalid JSON at byte " + std::to_string(i) + ": " + what);
  }
  void ws() { while (i < s.size() && (s[i] == ' ' || s[i] == '\n' || s[i] == '\t' || s[i] == '\r')) ++i; }
  bool eat(char c) { ws(); if (i < s.size() && s[i] == c) { ++i; return true; } return false; }
  void expect(char c) { if (!eat(c)) fail(std::string("expected '") + c + "'"); }
  bool word(const char* w) {
    size_t n = std::char_traits<char>::length(w);
    if (s.compare(i, n, w) == 0) { i += n; return true; }
    return false;
  }
  std::string str() {
    expect('"');
    std::string out;
    while (i < s.size() && s[i] != '"') {
      char c = s[i++];
      if (c == '\\') {
        if (i >= s.size()) fail("unterminated escape");
        char e = s[i++];
        switch (e) {
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'r': out += '\r'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'u': {
            if (i + 4 > s.size()) fail("short \\u escape");
            unsigned code = static_cast<unsigned>(std::strtoul(s.substr(i, 4).c_str(), nullptr, 16));
            i += 4;
            if (code < 0x80) out += static_cast<char>(code);
            else out += '?';
            break;
          }
          default: out += e;
        }
      } else {
        out += c;
      }
    }
    if (i >= s.size()) fail("unterminated string");
    ++i;
    return out;
  }
  Json value(int depth) {
    if (depth > 64) fail("nested too deeply");
    ws();
    if (i >= s.size()) fail("unexpected end");
    char c = s[i];
    if (c == '{') {
      ++i;
      Json o = Json::object();
      if (eat('}')) return o;
      do {
        ws();
        std::string k = str();
        expect(':');
        o.set(k, value(depth + 1));
      } while (eat(','));
      expect('}');
      return o;
    }
    if (c == '[') {
      ++i;
      Json a = Json::array();
      if (eat(']')) return a;
      do { a.push(value(depth + 1)); } while (eat(','));
      expect(']');
      return a;
    }
    if (c == '"') return Json(str());
    if (word("true")) return Json(true);
    if (word("false")) return Json(false);
    if (word("null")) return Json();
    char* end = nullptr;
    double d = std::strtod(s.c_str() + i, &end);
    if (end == s.c_str() + i) fail("unexpected character");
    i = static_cast<size_t>(end - s.c_str());
    return Json(d);
  }
};
}  // namespace

Json Json::parse(const std::string& text, const std::string& source) {
  Parser p{text, source};
  Json v = p.value(0);
  p.ws();
  if (p.i != text.size()) p.fail("trailing characters");
  return v;
}

}  // namespace biped::io
