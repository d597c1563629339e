// SPDX-License-Identifier: GPL-2.0-only
// The variables of the IsoPack decks (lammps-inputs/variables.tsv) and their checks, pure and
// header-only: the command check_variables (check_variables.cpp) applies them to the variables
// given with -var, and analysis/isopack_analysis/deckvars.py applies the same table, with the same forms and
// messages, to the drivers' --var (doc/study.md, "Variables").
//
// The table has one line per variable, tab-separated: name, decks (`all`, or deck file names
// separated by spaces), form, meaning; `#` starts a comment line. Forms:
//   number  number>0  number>=0  number(a,b]  number[a,b)  number(a,b)  number[a,b]
//   integer>=K  A|B|C (one of the words)  file (an existing file)  name (letters, digits, _)  path
#ifndef ISOPACK_DECK_VARIABLES_H
#define ISOPACK_DECK_VARIABLES_H

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace isopack {

struct DeckVariable {
  std::string name, decks, form, meaning;
};

inline std::vector<std::string> split(const std::string &text, char separator)
{
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, separator))
    if (!part.empty()) parts.push_back(part);
  return parts;
}

// The table's lines; `error` is set (and the result empty) if a line is malformed.
inline std::vector<DeckVariable> parse_variable_table(const std::string &text, std::string &error)
{
  std::vector<DeckVariable> table;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    number++;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::string field;
    std::istringstream cells(line);
    while (std::getline(cells, field, '\t')) fields.push_back(field);
    if (fields.size() != 4 || fields[0].empty() || fields[1].empty() || fields[2].empty()) {
      error = "line " + std::to_string(number) + ": expected 4 tab-separated fields (name, decks, form, meaning)";
      return {};
    }
    table.push_back({fields[0], fields[1], fields[2], fields[3]});
  }
  return table;
}

inline bool used_by(const DeckVariable &variable, const std::string &deck)
{
  const std::vector<std::string> decks = split(variable.decks, ' ');
  return std::find(decks.begin(), decks.end(), "all") != decks.end() ||
      std::find(decks.begin(), decks.end(), deck) != decks.end();
}

// A number as the decks' `if` and LAMMPS's numeric() read it: digits, point, exponent; finite.
inline bool parse_number(const std::string &text, double &value, bool &out_of_range)
{
  static const std::regex number(R"(^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$)");
  out_of_range = false;
  if (!std::regex_match(text, number)) return false;
  value = std::strtod(text.c_str(), nullptr);
  out_of_range = !std::isfinite(value);
  return !out_of_range;
}

inline bool parse_integer(const std::string &text, long long &value)
{
  static const std::regex integer(R"(^[+-]?[0-9]+$)");
  if (!std::regex_match(text, integer)) return false;
  errno = 0;
  value = std::strtoll(text.c_str(), nullptr, 10);
  return errno == 0;
}

// The interval of a form number(a,b], number[a,b), ...: false if it is no interval.
struct Interval {
  double low, high;
  bool low_closed, high_closed;
};
inline bool parse_interval(const std::string &bounds, Interval &interval)
{
  if (bounds.size() < 5 || (bounds.front() != '(' && bounds.front() != '[') ||
      (bounds.back() != ')' && bounds.back() != ']'))
    return false;
  const std::vector<std::string> ends = split(bounds.substr(1, bounds.size() - 2), ',');
  bool range = false;
  if (ends.size() != 2 || !parse_number(ends[0], interval.low, range) || !parse_number(ends[1], interval.high, range))
    return false;
  interval.low_closed = bounds.front() == '[';
  interval.high_closed = bounds.back() == ']';
  return true;
}

// "a number > 0", "one of A, B, C", ... for the messages.
inline std::string form_description(const std::string &form)
{
  if (form == "number") return "a number";
  if (form == "file") return "an existing file";
  if (form == "name") return "a name of letters, digits and _";
  if (form == "path") return "a path";
  if (form.rfind("number>=", 0) == 0) return "a number >= " + form.substr(8);
  if (form.rfind("number>", 0) == 0) return "a number > " + form.substr(7);
  if (form.rfind("integer>=", 0) == 0) return "an integer >= " + form.substr(9);
  Interval interval;
  if (form.rfind("number", 0) == 0 && parse_interval(form.substr(6), interval)) {
    const std::vector<std::string> ends = split(form.substr(7, form.size() - 8), ',');
    return "a number in " + form.substr(6, 1) + ends[0] + ", " + ends[1] + form.substr(form.size() - 1);
  }
  if (form.find('|') != std::string::npos) {
    const std::vector<std::string> words = split(form, '|');
    std::string text = "one of";
    for (size_t k = 0; k < words.size(); k++) text += (k ? ", " : " ") + words[k];
    return text;
  }
  return "";    // not a form
}

// What is wrong with `value` for `form` (as "<description>"), "" if nothing. A form that is no
// form is reported as such.
inline std::string value_problem(const std::string &form, const std::string &value)
{
  const std::string description = form_description(form);
  if (description.empty()) return "an unknown form '" + form + "' in the variables table";
  bool out_of_range = false;    // (a number beyond a double is no number)
  double number = 0.0;
  bool ok = false;
  if (form == "path") {
    ok = !value.empty();
  } else if (form == "file") {
    std::error_code error;
    ok = !value.empty() && std::filesystem::is_regular_file(value, error);
  } else if (form == "name") {
    ok = std::regex_match(value, std::regex("^[A-Za-z0-9_]+$"));
  } else if (form.rfind("integer>=", 0) == 0) {
    long long integer = 0, least = 0;
    ok = parse_integer(value, integer) && parse_integer(form.substr(9), least) && integer >= least;
  } else if (form.rfind("number", 0) == 0) {
    ok = parse_number(value, number, out_of_range);
    Interval interval;
    double bound = 0.0;
    bool unused = false;
    if (!ok || form == "number") {
    } else if (form.rfind("number>=", 0) == 0) {
      ok = parse_number(form.substr(8), bound, unused) && number >= bound;
    } else if (form.rfind("number>", 0) == 0) {
      ok = parse_number(form.substr(7), bound, unused) && number > bound;
    } else if (parse_interval(form.substr(6), interval)) {
      ok = (interval.low_closed ? number >= interval.low : number > interval.low) &&
          (interval.high_closed ? number <= interval.high : number < interval.high);
    }
  } else {
    const std::vector<std::string> words = split(form, '|');
    ok = std::find(words.begin(), words.end(), value) != words.end();
  }
  return ok ? "" : description;
}

// The message for one variable of a deck ("" if it is fine): as analysis/isopack_analysis/deckvars.py words it.
inline std::string variable_message(const std::string &deck, const DeckVariable &variable, const std::string &value)
{
  const std::string problem = value_problem(variable.form, value);
  if (problem.empty()) return "";
  if (variable.form == "file")
    return deck + ": input file " + value + " (-var " + variable.name + ") does not exist";
  double number = 0.0;
  bool out_of_range = false;
  parse_number(value, number, out_of_range);
  return deck + ": " + variable.name + " must be " + problem + " (got '" + value + "'" +
      (out_of_range ? ": out of the range of a double" : "") + ")";
}

inline size_t edit_distance(const std::string &a, const std::string &b)
{
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); j++) row[j] = j;
  for (size_t i = 1; i <= a.size(); i++) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); j++) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The message for a name the deck does not know.
inline std::string unknown_message(const std::string &deck, const std::string &name, const std::string &value,
                                   const std::vector<DeckVariable> &table)
{
  std::string known, closest;
  size_t best = 3;    // suggest names at most 2 edits away
  for (const auto &variable : table) {
    if (!used_by(variable, deck)) continue;
    known += (known.empty() ? "" : " ") + variable.name;
    const size_t distance = edit_distance(name, variable.name);
    if (distance < best) {
      best = distance;
      closest = variable.name;
    }
  }
  std::string elsewhere;
  for (const auto &variable : table)
    if (variable.name == name) elsewhere = variable.decks;
  return deck + ": unknown variable '" + name + "' (-var " + name + " " + value + ")" +
      (elsewhere.empty() ? "" : "; it is a variable of " + elsewhere + ", not of this deck") +
      (closest.empty() || !elsewhere.empty() ? "." : "; did you mean '" + closest + "'?") + " The variables of " +
      deck + ": " + known;
}

}    // namespace isopack

#endif
