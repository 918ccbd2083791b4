// The one keyword reader of every movbed input command: reads `keyword value ...` arguments in
// order and throws std::invalid_argument with a message that names the keyword, the allowed
// values or range, and what was given ("keyword 'cfl' expects a number, got 'x'"; a keyword
// that ends the line: "keyword 'cfl' needs a value: a number"). Each command turns the message
// into its LIGGGHTS error ("Illegal fix ... command: <message>").
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

namespace movbed::styles {

class KeywordReader {
 public:
  KeywordReader(int narg, char** arg, int first = 0) : narg_(narg), arg_(arg), i_(first) {}
  bool done() const { return i_ >= narg_; }
  std::string word() { return arg_[i_++]; }
  bool peek(const char* w) const { return i_ < narg_ && std::strcmp(arg_[i_], w) == 0; }
  // The next word, the value of key; expects (when given) says what it should be, for the
  // message where the line ends first.
  std::string value(const std::string& key, const std::string& expects = "") {
    if (i_ >= narg_)
      throw std::invalid_argument("keyword '" + key + "' needs a value" +
                                  (expects.empty() ? "" : ": " + expects));
    return arg_[i_++];
  }
  double number(const std::string& key) {
    const std::string expects = "a number";
    const std::string v = value(key, expects);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x)) throw bad(key, expects, v);
    return x;
  }
  // A number in (lo, hi] (lo_open) or [lo, hi]; the message names the range.
  double number_in(const std::string& key, double lo, double hi, bool lo_open) {
    const std::string expects =
        std::string("a number in ") + (lo_open ? "(" : "[") + format(lo) + ", " + format(hi) + "]";
    const std::string v = value(key, expects);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !(lo_open ? x > lo : x >= lo) || !(x <= hi))
      throw bad(key, expects, v);
    return x;
  }
  // A number > lo (strictly) or >= lo.
  double number_above(const std::string& key, double lo, bool strictly) {
    const std::string expects = std::string("a number ") + (strictly ? "> " : ">= ") + format(lo);
    const std::string v = value(key, expects);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x) || !(strictly ? x > lo : x >= lo))
      throw bad(key, expects, v);
    return x;
  }
  int integer(const std::string& key, int lo, int hi) {
    const std::string expects = "an integer " + std::to_string(lo) + ".." + std::to_string(hi);
    const std::string v = value(key, expects);
    char* end = nullptr;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || x < lo || x > hi) throw bad(key, expects, v);
    return static_cast<int>(x);
  }
  template <class E>
  E choice(const std::string& key, std::initializer_list<std::pair<const char*, E>> options) {
    std::string allowed;
    for (const auto& option : options)
      allowed += (allowed.empty() ? "" : "|") + std::string(option.first);
    const std::string v = value(key, allowed);
    for (const auto& [name, e] : options)
      if (v == name) return e;
    throw bad(key, allowed, v);
  }
  bool yes_no(const std::string& key) { return choice<bool>(key, {{"yes", true}, {"no", false}}); }

 private:
  static std::invalid_argument bad(const std::string& key, const std::string& expects,
                                   const std::string& got) {
    return std::invalid_argument("keyword '" + key + "' expects " + expects + ", got '" + got +
                                 "'");
  }
  static std::string format(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", x);
    return text;
  }

  int narg_;
  char** arg_;
  int i_;
};

// The range of every movbed `threads` keyword.
constexpr int kMaxThreads = 1024;

// The default of every movbed `threads` keyword, where the keyword is not given:
// OMP_NUM_THREADS (its first number: "4,2" gives 4), else 1 (also where it is not a number
// >= 1, which OpenMP ignores). Above kMaxThreads it throws the message of the keyword's range.
inline int default_threads() {
  const char* env = std::getenv("OMP_NUM_THREADS");
  const long n = env ? std::strtol(env, nullptr, 10) : 1;
  if (n > kMaxThreads)
    throw std::invalid_argument(
        "keyword 'threads' is not given, and its default, OMP_NUM_THREADS=" + std::string(env) +
        ", is above its range 1.." + std::to_string(kMaxThreads) +
        ": give threads, or a lower OMP_NUM_THREADS");
  return n >= 1 ? static_cast<int>(n) : 1;
}

}  // namespace movbed::styles
