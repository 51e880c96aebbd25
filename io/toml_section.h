// Reading a TOML table key by key (scene files, apparatus files): every error names the file,
// the line, the table and the key, and keys that were never asked for are refused as unknown
// (finish()). `Error` is the exception type the caller's readers throw.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <set>
#include <stdexcept>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "io/input_error.h"

namespace demcal {

// A TOML table being read: it remembers which keys were used, so that whatever is left over
// can be refused as unknown, and it names the file and line in every error.
template <class Error>
class TomlSection {
 public:
  TomlSection(const toml::table& t, std::string name, const std::string& origin)
      : t_(t), name_(std::move(name)), origin_(origin) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const toml::node* n = t_.get(key);
    const auto& src = n ? n->source() : t_.source();
    throw Error(fmt::format("{}:{}: [{}] {}: {}", origin_, src.begin.line, name_, key, what));
  }
  [[noreturn]] void fail_here(const std::string& what) const {
    throw Error(fmt::format("{}:{}: [{}] {}", origin_, t_.source().begin.line, name_, what));
  }
  bool has(const std::string& key) {
    used_.insert(key);
    return t_.contains(key);
  }
  double number(const std::string& key, double fallback, double lo = -HUGE_VAL, double hi = HUGE_VAL) {
    if (!has(key)) return fallback;
    return number_required(key, lo, hi);
  }
  double number_required(const std::string& key, double lo = -HUGE_VAL, double hi = HUGE_VAL) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) fail_here(fmt::format("missing key '{}' (a number)", key));
    double v;
    if (auto d = n->value<double>()) v = *d;
    else fail(key, "expected a number");
    if (!std::isfinite(v) || v < lo || v > hi) fail(key, fmt::format("{} is outside [{}, {}]", v, lo, hi));
    return v;
  }
  long integer(const std::string& key, long fallback, long lo, long hi) {
    if (!has(key)) return fallback;
    const toml::node* n = t_.get(key);
    auto v = n->value<int64_t>();
    if (!v || !n->is_integer()) fail(key, "expected an integer");
    if (*v < lo || *v > hi) fail(key, fmt::format("{} is outside [{}, {}]", *v, lo, hi));
    return static_cast<long>(*v);
  }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    auto v = t_.get(key)->value<bool>();
    if (!v || !t_.get(key)->is_boolean()) fail(key, "expected true or false");
    return *v;
  }
  std::string text(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed = {}) {
    if (!has(key)) return fallback;
    auto v = t_.get(key)->value<std::string>();
    if (!v || !t_.get(key)->is_string()) fail(key, "expected a string");
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), *v) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(key, fmt::format("'{}' is not one of: {}", *v, list));
    }
    return *v;
  }
  std::string text_required(const std::string& key) {
    if (!t_.contains(key)) fail_here(fmt::format("missing key '{}' (a string)", key));
    return text(key, "");
  }
  std::vector<double> numbers(const std::string& key, size_t count) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) fail_here(fmt::format("missing key '{}' (an array of {} numbers)", key, count));
    const toml::array* a = n->as_array();
    if (!a || (count && a->size() != count)) fail(key, fmt::format("expected an array of {} numbers", count ? count : 1));
    std::vector<double> out;
    for (const auto& e : *a) {
      auto d = e.value<double>();
      if (!d || !std::isfinite(*d)) fail(key, "expected numbers in the array");
      out.push_back(*d);
    }
    return out;
  }
  template <int D>
  Eigen::Matrix<double, D, 1> vec(const std::string& key) {
    const auto v = numbers(key, D);
    Eigen::Matrix<double, D, 1> out;
    for (int k = 0; k < D; ++k) out[k] = v[k];
    return out;
  }
  template <int D>
  Eigen::Matrix<double, D, 1> vec(const std::string& key, const Eigen::Matrix<double, D, 1>& fallback) {
    return has(key) ? vec<D>(key) : fallback;
  }
  const toml::array* array(const std::string& key) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) return nullptr;
    if (!n->is_array()) fail(key, "expected an array");
    return n->as_array();
  }
  const toml::table* table(const std::string& key) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(key, "expected a table");
    return n->as_table();
  }
  // Refuses keys that were never asked for.
  void finish() const {
    for (const auto& [k, v] : t_) {
      const std::string key(k.str());
      if (!used_.count(key)) {
        std::string known;
        for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
        throw Error(fmt::format("{}:{}: [{}] unknown key '{}' (known here: {})", origin_, v.source().begin.line,
                                     name_, key, known));
      }
    }
  }
  const std::string& name() const { return name_; }

 private:
  const toml::table& t_;
  std::string name_;
  const std::string& origin_;
  std::set<std::string> used_;
};

}  // namespace demcal
