// A small JSON reader for the tests: parses a document and lists every
// value by its dotted key path ("loop.latency_us.p50"), numbers parsed.
// Strict enough to reject malformed output (unbalanced, trailing junk).
#pragma once

#include <cctype>
#include <cstdlib>
#include <map>
#include <string>

namespace aquaservo::test {

/// Flattened JSON: path -> number (strings, booleans and null map to 0 and
/// are listed in `kinds` as "string", "bool", "null").
struct FlatJson {
  bool ok = false;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> kinds;
};

class JsonFlattener {
 public:
  explicit JsonFlattener(const std::string& text) : s_(text) {}

  FlatJson parse() {
    FlatJson out;
    out_ = &out;
    out.ok = value("") && (skip(), pos_ == s_.size());
    return out;
  }

 private:
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool eat(char c) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool string(std::string& v) {
    if (!eat('"')) return false;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      if (s_[pos_] == '\\') ++pos_;
      if (pos_ < s_.size()) v += s_[pos_++];
    }
    return eat('"');
  }
  bool value(const std::string& path) {
    skip();
    if (pos_ >= s_.size()) return false;
    const char c = s_[pos_];
    if (c == '{') {
      ++pos_;
      out_->kinds[path] = "object";
      if (eat('}')) return true;
      do {
        std::string key;
        if (!string(key) || !eat(':') || !value(path.empty() ? key : path + "." + key)) return false;
      } while (eat(','));
      return eat('}');
    }
    if (c == '[') {
      ++pos_;
      out_->kinds[path] = "array";
      if (eat(']')) return true;
      int i = 0;
      do {
        if (!value(path + "[" + std::to_string(i++) + "]")) return false;
      } while (eat(','));
      return eat(']');
    }
    if (c == '"') {
      std::string v;
      out_->kinds[path] = "string";
      return string(v);
    }
    for (const char* word : {"true", "false", "null"}) {
      const std::string w = word;
      if (s_.compare(pos_, w.size(), w) == 0) {
        pos_ += w.size();
        out_->kinds[path] = w == "null" ? "null" : "bool";
        return true;
      }
    }
    char* end = nullptr;
    const double v = std::strtod(s_.c_str() + pos_, &end);
    if (end == s_.c_str() + pos_) return false;
    pos_ = static_cast<std::size_t>(end - s_.c_str());
    out_->numbers[path] = v;
    out_->kinds[path] = "number";
    return true;
  }

  const std::string& s_;
  std::size_t pos_ = 0;
  FlatJson* out_ = nullptr;
};

}  // namespace aquaservo::test
