#pragma once
// A small JSON value (null, bool, number, string, array, object with insertion
// order kept) for the machine-readable outputs, with a writer and a strict parser.
// Parsing and string escaping go through nlohmann/json (RFC 8259, strict); numbers
// are written as the shortest text that reads back exactly, NaN/Inf as null (the
// project's missing value in JSON).
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace biped::io {

class Json {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::kBool), bool_(b) {}
  Json(double d) : type_(Type::kNumber), number_(d) {}
  Json(int i) : type_(Type::kNumber), number_(i) {}
  Json(long i) : type_(Type::kNumber), number_(static_cast<double>(i)) {}
  Json(long long i) : type_(Type::kNumber), number_(static_cast<double>(i)) {}
  Json(unsigned long i) : type_(Type::kNumber), number_(static_cast<double>(i)) {}
  Json(const char* s) : type_(Type::kString), string_(s) {}
  Json(std::string s) : type_(Type::kString), string_(std::move(s)) {}

  static Json array() { Json j; j.type_ = Type::kArray; return j; }
  static Json object() { Json j; j.type_ = Type::kObject; return j; }
  template <typename T>
  static Json arrayOf(const std::vector<T>& v) {
    Json j = array();
    for (const auto& x : v) j.push(Json(x));
    return j;
  }

  Type type() const { return type_; }
  bool isNull() const { return type_ == Type::kNull; }
  bool isObject() const { return type_ == Type::kObject; }
  bool isArray() const { return type_ == Type::kArray; }
  bool isNumber() const { return type_ == Type::kNumber; }

  // Object access: set() replaces or appends; operator[] on a missing key throws.
  Json& set(const std::string& key, Json value);
  const Json& operator[](const std::string& key) const;
  bool has(const std::string& key) const;
  const std::vector<std::pair<std::string, Json>>& items() const { return object_; }

  // Array access.
  Json& push(Json value);
  const Json& operator[](size_t i) const { return array_.at(i); }
  size_t size() const { return type_ == Type::kArray ? array_.size() : object_.size(); }

  double number() const;
  bool boolean() const;
  const std::string& string() const;

  // Writes with `indent` spaces per level (0: one line). Non-finite numbers are
  // written as null: JSON has no NaN.
  std::string dump(int indent = 2) const;
  // Strict RFC 8259 parser; throws InputError naming `source` and the byte offset on
  // bad text: unknown escapes (\q), bad \u escapes or lone surrogates, inf/NaN or
  // numbers out of double range, invalid UTF-8, trailing text, duplicate keys,
  // nesting deeper than 100.
  static Json parse(const std::string& text, const std::string& source);

 private:
  friend struct JsonAccess;  // the parser (json.cc)
  void dumpTo(std::string& out, int indent, int level) const;
  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0;
  std::string string_;
  std::vector<Json> array_;
  std::vector<std::pair<std::string, Json>> object_;
};

}  // namespace biped::io
