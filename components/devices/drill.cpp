// The drill's JSON (drill.h): a reader for what the hand-off uses (an array of flat objects
// whose values are strings, numbers and booleans), then each object read as an event.
#include "drill.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>

#include "messages.h"

namespace lifeline::devices {

// The text helpers the trace reader uses too, so that both word their errors alike.
using tracker::quoted;
namespace {

struct Value {
  enum class Kind { string, number, boolean } kind = Kind::string;
  std::string text;   // a string's
  double number = 0;  // a number's, or 1 and 0 for true and false
};
using Object = std::vector<std::pair<std::string, Value>>;

class JsonReader {
 public:
  explicit JsonReader(std::string_view text) : text_(text) {}

  std::vector<Object> array_of_objects() {
    std::vector<Object> out;
    expect('[', "'[' (a drill is an array of events)");
    if (!eat(']')) {
      do {
        out.push_back(object(static_cast<int>(out.size())));
      } while (eat(','));
      expect(']', "',' or ']'");
    }
    skip_space();
    if (at_ < text_.size()) fail("text after the array");
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw DrillError(-1, "not JSON at character " + std::to_string(at_ + 1) + ": " + what);
  }

  void skip_space() {
    while (at_ < text_.size() &&
           (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\n' || text_[at_] == '\r'))
      ++at_;
  }
  bool eat(char c) {
    skip_space();
    if (at_ < text_.size() && text_[at_] == c) {
      ++at_;
      return true;
    }
    return false;
  }
  void expect(char c, const char* what) {
    if (!eat(c)) fail(std::string("expected ") + what);
  }

  Object object(int index) {
    expect('{', "'{' (an event is an object)");
    Object fields;
    if (eat('}')) return fields;
    do {
      skip_space();
      std::string key = string();
      for (const auto& [seen, value] : fields)
        if (seen == key) throw DrillError(index, "key " + quoted(key) + " given twice");
      expect(':', "':'");
      fields.emplace_back(std::move(key), value());
    } while (eat(','));
    expect('}', "',' or '}'");
    return fields;
  }

  Value value() {
    skip_space();
    Value v;
    if (at_ < text_.size() && text_[at_] == '"') {
      v.text = string();
    } else if (literal("true")) {
      v.kind = Value::Kind::boolean;
      v.number = 1;
    } else if (literal("false")) {
      v.kind = Value::Kind::boolean;
      v.number = 0;
    } else {
      v.kind = Value::Kind::number;
      v.number = number();
    }
    return v;
  }

  bool literal(std::string_view word) {
    if (text_.substr(at_, word.size()) != word) return false;
    at_ += word.size();
    return true;
  }

  // A JSON number, finite.
  double number() {
    const std::size_t start = at_;
    while (at_ < text_.size() &&
           (std::string_view("+-.eE0123456789").find(text_[at_]) != std::string_view::npos))
      ++at_;
    double d = 0;
    const char* first = text_.data() + start;
    const char* last = text_.data() + at_;
    const auto [end, ec] = std::from_chars(first, last, d, std::chars_format::general);
    if (at_ == start || ec != std::errc() || end != last || !std::isfinite(d)) {
      at_ = start;
      fail("expected a string, a number, true or false");
    }
    return d;
  }

  std::string string() {
    if (at_ >= text_.size() || text_[at_] != '"') fail("expected a string");
    ++at_;
    std::string out;
    while (at_ < text_.size() && text_[at_] != '"') {
      const char c = text_[at_++];
      if (static_cast<unsigned char>(c) < 0x20) fail("a control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (at_ >= text_.size()) break;
      const char e = text_[at_++];
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out += e;
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u':
          append_utf8(out, code_point());
          break;
        default:
          --at_;  // at the letter after the backslash
          fail("an unknown escape in a string");
      }
    }
    if (at_ >= text_.size()) fail("a string without its closing '\"'");
    ++at_;
    return out;
  }

  // After "\u": four hex digits, and a low surrogate's after a high one.
  std::uint32_t code_point() {
    std::uint32_t u = hex4();
    if (u >= 0xD800 && u < 0xDC00 && text_.substr(at_, 2) == "\\u") {
      at_ += 2;
      const std::uint32_t low = hex4();
      if (low < 0xDC00 || low >= 0xE000) fail("a high surrogate without its low one");
      u = 0x10000 + ((u - 0xD800) << 10) + (low - 0xDC00);
    }
    return u;
  }
  std::uint32_t hex4() {
    std::uint32_t u = 0;
    if (at_ + 4 > text_.size()) fail("expected four hex digits after \\u");
    const auto [end, ec] = std::from_chars(text_.data() + at_, text_.data() + at_ + 4, u, 16);
    if (ec != std::errc() || end != text_.data() + at_ + 4)
      fail("expected four hex digits after \\u");
    at_ += 4;
    return u;
  }
  static void append_utf8(std::string& out, std::uint32_t u) {
    if (u < 0x80) {
      out += static_cast<char>(u);
    } else if (u < 0x800) {
      out += static_cast<char>(0xC0 | (u >> 6));
      out += static_cast<char>(0x80 | (u & 0x3F));
    } else if (u < 0x10000) {
      out += static_cast<char>(0xE0 | (u >> 12));
      out += static_cast<char>(0x80 | ((u >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (u & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (u >> 18));
      out += static_cast<char>(0x80 | ((u >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((u >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (u & 0x3F));
    }
  }

  std::string_view text_;
  std::size_t at_ = 0;
};

// One object as an event: "at" and exactly one action, with the fields that action takes.
class EventReader {
 public:
  EventReader(const Object& fields, int index) : fields_(fields), index_(index) {
    for (const auto& [key, value] : fields_)
      if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end())
        fail("unknown key " + quoted(key) +
             " (expected at, set, to, press, for, move, over, left or right)");
  }

  DrillEvent event() const {
    DrillEvent e;
    e.at = number("at", true);
    const char* action = nullptr;
    for (const char* key : {"set", "press", "move", "left", "right"})
      if (find(key) != nullptr) {
        if (action != nullptr)
          fail(std::string("expected one action, got '") + action + "' and '" + key + "'");
        action = key;
      }
    if (action == nullptr) fail("expected one of set, press, move, left or right");
    const std::string_view a = action;
    if (a == "left" || a == "right") {
      only(action, {});
      e.action = DrillAction::gesture;
      e.hand = a == "left" ? Hand::left : Hand::right;
      e.gesture = text(action);
      return e;
    }
    e.target = text(action);
    if (a == "set") {
      only(action, {"to"});
      e.value = number("to", true);
    } else if (a == "press") {
      only(action, {"for"});
      e.action = DrillAction::press;
      e.value = 1;
      e.duration = number("for", true);
    } else {
      only(action, {"to", "over"});
      e.action = DrillAction::move;
      e.value = number("to", true);
      e.duration = number("over", false);
    }
    return e;
  }

 private:
  static constexpr std::array<std::string_view, 9> kKeys{"at",   "set",  "to",   "press", "for",
                                                         "move", "over", "left", "right"};

  [[noreturn]] void fail(const std::string& message) const { throw DrillError(index_, message); }

  const Value* find(std::string_view key) const {
    for (const auto& [k, v] : fields_)
      if (k == key) return &v;
    return nullptr;
  }
  // Every key is "at", the action or one of `with`.
  void only(std::string_view action, std::initializer_list<std::string_view> with) const {
    for (const auto& [key, value] : fields_)
      if (key != "at" && key != action && std::find(with.begin(), with.end(), key) == with.end())
        fail(quoted(key) + " does not go with " + quoted(action));
  }
  double number(const char* key, bool required) const {
    const Value* v = find(key);
    if (v == nullptr) {
      if (required) fail(std::string("missing '") + key + "'");
      return 0;
    }
    // A boolean is a value only where a reading is set.
    const bool boolean_allowed = std::string_view(key) == "to";
    if (v->kind == Value::Kind::string || (v->kind == Value::Kind::boolean && !boolean_allowed))
      fail(std::string("'") + key + "' must be a number");
    return v->number;
  }
  std::string text(const char* key) const {
    const Value* v = find(key);
    if (v->kind != Value::Kind::string) fail(std::string("'") + key + "' must be a string");
    return v->text;
  }

  const Object& fields_;
  int index_;
};

}  // namespace

std::vector<DrillEvent> read_drill(std::string_view json) {
  std::vector<DrillEvent> drill;
  const std::vector<Object> objects = JsonReader(json).array_of_objects();
  for (std::size_t i = 0; i < objects.size(); ++i)
    drill.push_back(EventReader(objects[i], static_cast<int>(i)).event());
  return drill;
}

Script parse_drill(std::string_view json) {
  return drill_script(read_drill(json));
}

}  // namespace lifeline::devices
