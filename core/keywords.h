// One table per enum of the keywords that name its values in files, on the command line and in
// reports, so that parsing, printing and the "expected one of" text of an error come from the
// same list (adding a value is one row). Every room uses it for its enums:
//
//   enum class Colour { red, green };
//   inline constexpr KeywordTable<Colour, 2> kColourKeywords{{{Colour::red, "red"}, {Colour::green, "green"}}};
//   to_keyword(kColourKeywords, Colour::red)         -> "red"
//   parse_keyword(kColourKeywords, "green", "colour") -> Colour::green, or throws
//       std::invalid_argument("unknown colour 'blue' (expected red or green)")
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace demcal {

template <class E>
struct Keyword {
  E value;
  const char* name;
};

template <class E, std::size_t N>
using KeywordTable = std::array<Keyword<E>, N>;

// The keyword of `value`; "?" for a value the table does not hold (an out-of-range cast).
template <class E, std::size_t N>
constexpr const char* to_keyword(const KeywordTable<E, N>& table, E value) {
  for (const auto& k : table)
    if (k.value == value) return k.name;
  return "?";
}

template <class E, std::size_t N>
constexpr std::optional<E> find_keyword(const KeywordTable<E, N>& table, std::string_view name) {
  for (const auto& k : table)
    if (name == k.name) return k.value;
  return std::nullopt;
}

// "a, b or c": the table's keywords for an error message.
template <class E, std::size_t N>
std::string keyword_list(const KeywordTable<E, N>& table) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) out += i + 1 == N ? " or " : ", ";
    out += table[i].name;
  }
  return out;
}

// The table's keywords in order (for a command line's choices or a file reader's allowed values).
template <class E, std::size_t N>
std::vector<std::string> keyword_names(const KeywordTable<E, N>& table) {
  std::vector<std::string> out;
  for (const auto& k : table) out.emplace_back(k.name);
  return out;
}

// The value named `name`; throws std::invalid_argument "unknown <what> '<name>' (expected ...)".
template <class E, std::size_t N>
E parse_keyword(const KeywordTable<E, N>& table, std::string_view name, std::string_view what) {
  if (const auto v = find_keyword(table, name)) return *v;
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) + "' (expected " +
                              keyword_list(table) + ")");
}

}  // namespace demcal
