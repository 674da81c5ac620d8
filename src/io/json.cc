// io::Json on nlohmann/json: the value tree keeps the project's small API, parsing is
// nlohmann's strict SAX parser, strings are escaped by its serializer, numbers are
// written as formatDouble() text (shortest round trip).
#include "biped/io/json.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "biped/io/csv.h"
#include "biped/core/error.h"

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

// A JSON string literal for `s`: nlohmann's escaping (quotes, backslash, control
// characters); bytes that are not UTF-8 become U+FFFD instead of failing the write.
void escapeTo(std::string& out, const std::string& s) {
  out += nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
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
      else appendDouble(out, number_);
      break;
    case Type::kString: escapeTo(out, string_); break;
    case Type::kArray: {
      if (array_.empty()) { out += "[]"; break; }
      // Arrays of scalars stay on one line ([0.05, 0.05, 0.05, 0.05]).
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

// Appends to an open container without Json::set's search for an existing key: the
// parser has checked the key is new (keeps parsing linear in the number of keys).
struct JsonAccess {
  static void append(Json& container, std::string key, Json v) {
    if (container.type_ == Json::Type::kObject) container.object_.emplace_back(std::move(key), std::move(v));
    else container.array_.push_back(std::move(v));
  }
};

namespace {

constexpr size_t kMaxDepth = 100;

// Builds the Json tree from nlohmann's SAX events. Open containers live on a stack
// of values (not pointers into their parents, which move as the parents grow).
class Builder final : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit Builder(const std::string& source) : source_(source) {}

  Json take() { return std::move(root_); }

  bool null() override { return add(Json()); }
  bool boolean(bool v) override { return add(Json(v)); }
  bool number_integer(number_integer_t v) override { return add(Json(static_cast<double>(v))); }
  bool number_unsigned(number_unsigned_t v) override { return add(Json(static_cast<double>(v))); }
  bool number_float(number_float_t v, const string_t& text) override {
    if (!std::isfinite(v)) fail("number " + text + " is out of range for a double");
    return add(Json(v));
  }
  bool string(string_t& v) override { return add(Json(std::move(v))); }
  bool binary(binary_t&) override { fail("binary values are not JSON"); }
  bool start_object(std::size_t) override { return open(Json::object()); }
  bool key(string_t& k) override {
    if (!keys_seen_.back().insert(k).second) fail("key '" + k + "' appears twice");
    keys_.back() = std::move(k);
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(Json::array()); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& ex) override {
    // "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error
    // while parsing value - invalid literal; last read: 'inf'": keep what follows the
    // position, which is the part a user can act on.
    std::string what = ex.what();
    const size_t colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw InputError(source_ + ": invalid JSON at byte " + std::to_string(position) + ": " + what);
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    throw InputError(source_ + ": invalid JSON: " + what);
  }
  bool add(Json v) {
    if (stack_.empty()) {
      root_ = std::move(v);
    } else {
      JsonAccess::append(stack_.back(), std::move(keys_.back()), std::move(v));
    }
    return true;
  }
  bool open(Json container) {
    if (stack_.size() >= kMaxDepth)
      fail("nested deeper than " + std::to_string(kMaxDepth) + " levels");
    stack_.push_back(std::move(container));
    keys_.emplace_back();
    keys_seen_.emplace_back();
    return true;
  }
  bool close() {
    Json done = std::move(stack_.back());
    stack_.pop_back();
    keys_.pop_back();
    keys_seen_.pop_back();
    return add(std::move(done));
  }

  const std::string& source_;
  Json root_;
  std::vector<Json> stack_;
  std::vector<std::string> keys_;
  std::vector<std::unordered_set<std::string>> keys_seen_;
};

}  // namespace

Json Json::parse(const std::string& text, const std::string& source) {
  Builder b(source);
  nlohmann::json::sax_parse(text, &b, nlohmann::json::input_format_t::json, /*strict=*/true,
                            /*ignore_comments=*/false);
  return b.take();
}

}  // namespace biped::io
