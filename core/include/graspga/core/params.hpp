#pragma once
/// @file
/// The parameter protocol of every stage. Each params struct S has a free function
/// `template <class V> void visit(V& v, S& s)` that names its fields, once, with their
/// option name, unit, range and meaning (as Drake's Serialize(Archive*) does). Every binding
/// walks it: the command line (apps/), `--config` and the JSON echo in grasps.json
/// (pipeline/), `--print-config`, the Python keywords. A default, a range or a unit is
/// therefore written in one place: the struct and its visit(). A visitor implements:
///
///   v.value(name, field, help, lo, hi)        a number or count (bounds inclusive), in the
///                                             unit the help names
///   v.length(name, field_m, help, lo_m, hi_m) metres in the field, millimetres where typed
///   v.choice(name, field, help)               an enum, by the names of enum_names<E>()
///   v.text(name, field, help)                 a word or a path (std::string)
///   v.texts(name, field, help)                several words or paths (std::vector<std::string>)
///   v.flag(name, field, help, inverted)       a switch: given means true (inverted: false)
///   v.numbers(name, field, help, count, lo, hi) a list of `count` numbers (std::vector<T>),
///                                             empty when not given
///   v.optional(name, field, help, lo, hi)     a number that may be unset (std::optional<double>)
///   v.group(name, substruct)                  a nested struct (visit(v, substruct))
///
/// Names are the long option names (`max-q`); typed values are in the option's unit.
/// ParamFields, ParamSetter and ParamRangeCheck below are the bindings that need no library.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "graspga/core/error.hpp"

namespace graspga {

/// Each enum's names, in the order shown in help texts (specialised beside each enum).
template <class E>
const std::vector<std::pair<std::string, E>>& enum_names();

/// The name of an enum value ("ga", "closure", ...).
template <class E>
std::string enum_name(E value) {
  for (const auto& [name, v] : enum_names<E>())
    if (v == value) return name;
  return "?";
}
/// "a, b or c": the names of an enum, for messages.
template <class E>
std::string enum_choices() {
  std::string s;
  const auto& names = enum_names<E>();
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i].first;
  return s;
}
/// @throws Error(kUsage) naming `what` (an option) and the choices.
template <class E>
E parse_enum(const std::string& name, const std::string& what) {
  for (const auto& [n, v] : enum_names<E>())
    if (n == name) return v;
  throw Error(ErrorKind::kUsage, what + " expects " + enum_choices<E>() + ", got '" + name + "'");
}

namespace params_detail {

/// A number as it is shown and typed (default stream formatting: 3, 0.05, 100000).
template <class T>
std::string show(const T& x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

/// A typed number: the whole text a finite number of type T within [lo, hi].
/// @throws Error(kUsage) naming the option.
template <class T>
T parse_number(const std::string& option, const std::string& text, T lo, T hi) {
  const auto fail = [&](const std::string& why) {
    return Error(ErrorKind::kUsage, option + ": " + why + ", got '" + text + "'");
  };
  if (text.empty()) throw fail("expects a number");
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  T v{};
  if constexpr (std::is_floating_point_v<T>) {
    const double d = std::strtod(s, &end);
    if (end == s || *end != '\0') throw fail("expects a number");
    if (!std::isfinite(d)) throw fail("must be a finite number");
    // In range before the cast: a double beyond a float's range does not convert.
    if (d < static_cast<double>(lo) || d > static_cast<double>(hi))
      throw fail("must be in [" + show(lo) + ", " + show(hi) + "]");
    v = static_cast<T>(d);
  } else if constexpr (std::is_unsigned_v<T>) {
    if (text.find('-') != std::string::npos) throw fail("must not be negative");
    const unsigned long long u = std::strtoull(s, &end, 10);
    if (end == s || *end != '\0') throw fail("expects a whole number");
    if (errno == ERANGE || u > std::numeric_limits<T>::max()) throw fail("is out of range");
    v = static_cast<T>(u);
  } else {
    const long long i = std::strtoll(s, &end, 10);
    if (end == s || *end != '\0') throw fail("expects a whole number");
    if (errno == ERANGE || i < std::numeric_limits<T>::min() || i > std::numeric_limits<T>::max())
      throw fail("is out of range");
    v = static_cast<T>(i);
  }
  if (v < lo || v > hi) throw fail("must be in [" + show(lo) + ", " + show(hi) + "]");
  return v;
}

/// "a,b,c" as its items.
inline std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, ',')) out.push_back(item);
  if (!s.empty() && s.back() == ',') out.emplace_back();
  return out;
}

}  // namespace params_detail

/// One field as it is typed and shown: its option name, its values as text in the option's
/// unit (none: not set), its help, and its kind.
struct ParamField {
  enum class Kind { kValue, kLength, kChoice, kText, kTexts, kFlag, kNumbers, kOptional };
  std::string name;
  std::vector<std::string> values;
  std::string help;
  Kind kind = Kind::kValue;
  std::string group;  ///< the innermost group it was visited in ("" at the top)
  std::string lo, hi;                ///< a number's range, as typed ("" for other kinds)
  std::vector<std::string> choices;  ///< an enum's names
  std::size_t count = 0;             ///< a list of numbers: how many (0: any)
};

/// Every field of a params struct, in visit() order, as text (ParamField).
class ParamFields {
 public:
  template <class T>
  void value(const char* name, T& x, const std::string& help, T lo, T hi) {
    add(name, {params_detail::show(x)}, help, ParamField::Kind::kValue);
    fields.back().lo = params_detail::show(lo);
    fields.back().hi = params_detail::show(hi);
  }
  void length(const char* name, double& x_m, const std::string& help, double lo_m, double hi_m) {
    add(name, {params_detail::show(1000.0 * x_m)}, help, ParamField::Kind::kLength);
    fields.back().lo = params_detail::show(1000.0 * lo_m);
    fields.back().hi = params_detail::show(1000.0 * hi_m);
  }
  template <class E>
  void choice(const char* name, E& x, const std::string& help) {
    add(name, {enum_name(x)}, help, ParamField::Kind::kChoice);
    for (const auto& [n, v] : enum_names<E>()) fields.back().choices.push_back(n);
  }
  void text(const char* name, std::string& x, const std::string& help) {
    add(name, x.empty() ? std::vector<std::string>{} : std::vector<std::string>{x}, help, ParamField::Kind::kText);
  }
  void texts(const char* name, std::vector<std::string>& x, const std::string& help) {
    add(name, x, help, ParamField::Kind::kTexts);
  }
  void flag(const char* name, bool& x, const std::string& help, bool inverted = false) {
    add(name, {x != inverted ? "true" : "false"}, help, ParamField::Kind::kFlag);
  }
  template <class T>
  void numbers(const char* name, std::vector<T>& x, const std::string& help, std::size_t count, T lo, T hi) {
    std::vector<std::string> v;
    for (const T& e : x) v.push_back(params_detail::show(e));
    add(name, v, help, ParamField::Kind::kNumbers);
    fields.back().lo = params_detail::show(lo);
    fields.back().hi = params_detail::show(hi);
    fields.back().count = count;
  }
  void optional(const char* name, std::optional<double>& x, const std::string& help, double lo, double hi) {
    add(name, x ? std::vector<std::string>{params_detail::show(*x)} : std::vector<std::string>{}, help,
        ParamField::Kind::kOptional);
    fields.back().lo = params_detail::show(lo);
    fields.back().hi = params_detail::show(hi);
  }
  template <class S>
  void group(const char* name, S& s) {
    const std::string parent = group_;
    group_ = name;
    visit(*this, s);
    group_ = parent;
  }

  std::vector<ParamField> fields;

 private:
  void add(const char* name, std::vector<std::string> values, const std::string& help, ParamField::Kind kind) {
    fields.push_back({name, std::move(values), help, kind, group_, {}, {}, {}, 0});
  }
  std::string group_;
};

/// The fields of `params` as text.
template <class P>
std::vector<ParamField> param_fields(const P& params) {
  ParamFields f;
  P copy = params;  // visit() walks mutable fields; this only reads them
  visit(f, copy);
  return f.fields;
}

/// Sets one field, by its option name, from its typed values (each range-checked as the
/// command line checks it; a list's items one value each, or one comma-separated value).
/// `found()` is false after a walk where no field has that name.
class ParamSetter {
 public:
  ParamSetter(std::string name, std::vector<std::string> values) : name_(std::move(name)), values_(std::move(values)) {}

  template <class T>
  void value(const char* name, T& x, const std::string&, T lo, T hi) {
    if (!mine(name)) return;
    x = params_detail::parse_number<T>(option(), one(), lo, hi);
  }
  void length(const char* name, double& x_m, const std::string&, double lo_m, double hi_m) {
    if (!mine(name)) return;
    x_m = 0.001 * params_detail::parse_number<double>(option(), one(), 1000.0 * lo_m, 1000.0 * hi_m);
  }
  template <class E>
  void choice(const char* name, E& x, const std::string&) {
    if (!mine(name)) return;
    x = parse_enum<E>(one(), option());
  }
  void text(const char* name, std::string& x, const std::string&) {
    if (!mine(name)) return;
    x = one();
  }
  void texts(const char* name, std::vector<std::string>& x, const std::string&) {
    if (!mine(name)) return;
    x.clear();
    for (const auto& v : values_)
      for (const auto& item : params_detail::split_commas(v)) x.push_back(item);
  }
  void flag(const char* name, bool& x, const std::string&, bool inverted = false) {
    if (!mine(name)) return;
    bool on = true;
    if (!values_.empty()) {
      const std::string& v = one();
      if (v == "true" || v == "1" || v == "yes" || v == "on")
        on = true;
      else if (v == "false" || v == "0" || v == "no" || v == "off")
        on = false;
      else
        throw Error(ErrorKind::kUsage, option() + " is a switch: true or false, got '" + v + "'");
    }
    x = on != inverted;
  }
  template <class T>
  void numbers(const char* name, std::vector<T>& x, const std::string&, std::size_t count, T lo, T hi) {
    if (!mine(name)) return;
    std::vector<std::string> items;
    for (const auto& v : values_)
      for (const auto& item : params_detail::split_commas(v)) items.push_back(item);
    if (count > 0 && items.size() != count)
      throw Error(ErrorKind::kUsage, option() + " expects " + std::to_string(count) + " numbers, got " +
                                         std::to_string(items.size()));
    x.clear();
    for (const auto& item : items) x.push_back(params_detail::parse_number<T>(option(), item, lo, hi));
  }
  void optional(const char* name, std::optional<double>& x, const std::string&, double lo, double hi) {
    if (!mine(name)) return;
    x = params_detail::parse_number<double>(option(), one(), lo, hi);
  }
  template <class S>
  void group(const char*, S& s) {
    visit(*this, s);
  }
  bool found() const { return found_; }

 private:
  bool mine(const char* name) {
    if (found_ || name_ != name) return false;
    found_ = true;
    return true;
  }
  std::string option() const { return "--" + name_; }
  const std::string& one() const {
    if (values_.size() != 1)
      throw Error(ErrorKind::kUsage,
                  option() + " expects one value, got " + std::to_string(values_.size()));
    return values_[0];
  }
  std::string name_;
  std::vector<std::string> values_;
  bool found_ = false;
};

/// Sets the field `name` of `params` from its typed values. @returns false when `params`
/// has no such field. @throws Error(kUsage) for a bad value.
template <class P>
bool set_param(P& params, const std::string& name, std::vector<std::string> values) {
  ParamSetter s(name, std::move(values));
  visit(s, params);
  return s.found();
}

/// Checks each field against the range its visit() states (a value set in code, or read
/// by a binding that does not check). @throws Error(kUsage) naming the option.
class ParamRangeCheck {
 public:
  template <class T>
  void value(const char* name, const T& x, const std::string&, T lo, T hi) {
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(x)) throw Error(ErrorKind::kUsage, std::string("--") + name + " must be a finite number");
    }
    if (x < lo || x > hi)
      throw Error(ErrorKind::kUsage, std::string("--") + name + " must be in [" + std::to_string(lo) + ", " +
                                         std::to_string(hi) + "], got " + std::to_string(x));
  }
  void length(const char* name, const double& x, const std::string& help, double lo, double hi) {
    value(name, x, help, lo, hi);
  }
  template <class E>
  void choice(const char*, const E&, const std::string&) {}
  void text(const char*, const std::string&, const std::string&) {}
  void texts(const char*, const std::vector<std::string>&, const std::string&) {}
  void flag(const char*, const bool&, const std::string&, bool = false) {}
  template <class T>
  void numbers(const char* name, const std::vector<T>& x, const std::string& help, std::size_t count, T lo, T hi) {
    if (!x.empty() && count > 0 && x.size() != count)
      throw Error(ErrorKind::kUsage, std::string("--") + name + " expects " + std::to_string(count) + " numbers");
    for (const T& e : x) value(name, e, help, lo, hi);
  }
  void optional(const char* name, const std::optional<double>& x, const std::string& help, double lo, double hi) {
    if (x) value(name, *x, help, lo, hi);
  }
  template <class S>
  void group(const char*, S& s) {
    visit(*this, s);
  }
};

/// Every field of `params` within its range. @throws Error(kUsage) naming the option.
template <class P>
void check_ranges(const P& params) {
  ParamRangeCheck check;
  P fields = params;  // visit() walks mutable fields; the check only reads them
  visit(check, fields);
}

/// A preset (PlannerParams::paper()) applied over `params`: each field where it differs from
/// the defaults, except the names in `keep` (given by the user). The preset is the params
/// struct's own: nothing of it is repeated here. @returns the names it set.
template <class P>
std::set<std::string> apply_preset(P& params, const P& preset, const std::set<std::string>& keep) {
  const std::vector<ParamField> def = param_fields(P{}), pre = param_fields(preset);
  std::set<std::string> set;
  for (std::size_t i = 0; i < pre.size(); ++i) {
    if (pre[i].values == def[i].values || keep.count(pre[i].name)) continue;
    set_param(params, pre[i].name, pre[i].values);
    set.insert(pre[i].name);
  }
  return set;
}

}  // namespace graspga
