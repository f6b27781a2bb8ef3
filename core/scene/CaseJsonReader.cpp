#include "core/scene/CaseJsonReader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace liqdem::case_json {

std::string child_pointer(const std::string& parent, std::string_view key) {
  // RFC 6901: '~' becomes "~0" and '/' becomes "~1".
  std::string out = parent + "/";
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string child_pointer(const std::string& parent, std::size_t index) {
  return parent + "/" + std::to_string(index);
}

std::string format_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above = lo_inclusive ? x >= lo : x > lo;
  const bool below = hi_inclusive ? x <= hi : x < hi;
  return above && below;
}

std::string Range::describe() const {
  std::string u;
  if (!unit.empty()) (u = " ") += unit;
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return std::string(lo_inclusive ? "in [" : "in (") + format_number(lo) + ", " +
           format_number(hi) + (hi_inclusive ? "]" : ")") + u;
  if (has_lo) return std::string(lo_inclusive ? ">= " : "> ") + format_number(lo) + u;
  if (has_hi) return std::string(hi_inclusive ? "<= " : "< ") + format_number(hi) + u;
  return unit.empty() ? "" : "in" + u;
}

Range positive(std::string_view unit) {
  return {0.0, false, std::numeric_limits<double>::infinity(), true, unit};
}
Range non_negative(std::string_view unit) {
  return {0.0, true, std::numeric_limits<double>::infinity(), true, unit};
}
Range interval(double lo, bool lo_inclusive, double hi, bool hi_inclusive, std::string_view unit) {
  return {lo, lo_inclusive, hi, hi_inclusive, unit};
}

namespace {
std::string number_expectation(const Range& range) {
  const std::string d = range.describe();
  return d.empty() ? "a number" : "a number " + d;
}
}  // namespace

std::optional<double> read_number(const json& v, const std::string& path, const Range& range,
                                  CaseErrors& errors) {
  if (!v.is_number()) {
    errors.add(path, "expected " + number_expectation(range) + ", got " + v.type_name());
    return std::nullopt;
  }
  const double x = v.get<double>();
  if (!range.contains(x)) {
    errors.add(path, "expected " + number_expectation(range) + ", got " + format_number(x));
    return std::nullopt;
  }
  return x;
}

std::optional<long long> read_integer(const json& v, const std::string& path, long long lo,
                                      long long hi, CaseErrors& errors) {
  const std::string expected =
      "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (v.is_number_unsigned()) {
    // nlohmann stores every non-negative integer literal as unsigned.
    const auto u = v.get<unsigned long long>();
    if (u <= static_cast<unsigned long long>(hi) && static_cast<long long>(u) >= lo)
      return static_cast<long long>(u);
    errors.add(path, expected + ", got " + std::to_string(u));
    return std::nullopt;
  }
  if (v.is_number_integer()) {
    const auto i = v.get<long long>();
    if (i >= lo && i <= hi) return i;
    errors.add(path, expected + ", got " + std::to_string(i));
    return std::nullopt;
  }
  errors.add(
      path, expected + ", got " + (v.is_number() ? format_number(v.get<double>()) : v.type_name()));
  return std::nullopt;
}

std::optional<bool> read_boolean(const json& v, const std::string& path, CaseErrors& errors) {
  if (v.is_boolean()) return v.get<bool>();
  errors.add(path, std::string("expected true or false, got ") + v.type_name());
  return std::nullopt;
}

std::optional<std::string> read_string(const json& v, const std::string& path, CaseErrors& errors) {
  if (v.is_string()) return v.get<std::string>();
  errors.add(path, std::string("expected a string, got ") + v.type_name());
  return std::nullopt;
}

bool expect_array(const json& v, const std::string& path, CaseErrors& errors) {
  if (v.is_array()) return true;
  errors.add(path, std::string("expected an array, got ") + v.type_name());
  return false;
}

std::optional<Vec3> read_vec3(const json& v, const std::string& path, const Range& range,
                              CaseErrors& errors) {
  if (!v.is_array() || v.size() != 3) {
    errors.add(path, "expected an array of 3 numbers [x, y, z], got " +
                         (v.is_array() ? std::to_string(v.size()) + " elements"
                                       : std::string(v.type_name())));
    return std::nullopt;
  }
  Vec3 out;
  bool ok = true;
  for (int a = 0; a < 3; ++a) {
    const auto x = read_number(v[a], child_pointer(path, std::size_t(a)), range, errors);
    if (x)
      out[a] = *x;
    else
      ok = false;
  }
  return ok ? std::optional<Vec3>(out) : std::nullopt;
}

std::optional<std::array<int, 3>> read_int3(const json& v, const std::string& path, int lo,
                                            CaseErrors& errors) {
  if (!v.is_array() || v.size() != 3) {
    errors.add(path, "expected an array of 3 integers, got " +
                         (v.is_array() ? std::to_string(v.size()) + " elements"
                                       : std::string(v.type_name())));
    return std::nullopt;
  }
  std::array<int, 3> out{};
  bool ok = true;
  for (int a = 0; a < 3; ++a) {
    const auto i = read_integer(v[a], child_pointer(path, std::size_t(a)), lo,
                                std::numeric_limits<int>::max(), errors);
    if (i)
      out[a] = static_cast<int>(*i);
    else
      ok = false;
  }
  return ok ? std::optional<std::array<int, 3>>(out) : std::nullopt;
}

std::string quoted_list(const std::vector<std::string_view>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += ", ";
    out += '"';
    out += names[i];
    out += '"';
  }
  return out;
}

ObjectReader::ObjectReader(const json& value, std::string path, std::string_view kind,
                           CaseErrors& errors)
    : path_(std::move(path)), kind_(kind), errors_(errors) {
  for (const CaseObjectKind& k : case_object_kinds())
    if (k.name == kind) accepted_ = &k.keys;
  if (!accepted_) throw std::logic_error("case parser: no object kind '" + std::string(kind) + "'");
  if (!value.is_object()) {
    errors_.add(path_, "expected an object (" + std::string(kind) + "), got " + value.type_name());
    return;
  }
  object_ = &value;
  for (const auto& item : value.items()) {
    if (std::find(accepted_->begin(), accepted_->end(), item.key()) == accepted_->end())
      errors_.add(path_of(item.key()),
                  "unknown key \"" + item.key() + "\"; allowed here: " + quoted_list(*accepted_));
  }
}

ObjectReader::~ObjectReader() {
  if (!object_) return;
  for (std::string_view key : *accepted_)
    if (has(key) && std::find(taken_.begin(), taken_.end(), key) == taken_.end())
      errors_.add(path_of(key), "internal error: the parser accepts this key but did not read it");
}

bool ObjectReader::has(std::string_view key) const { return object_ && object_->contains(key); }

const json* ObjectReader::take(std::string_view key) {
  if (std::find(accepted_->begin(), accepted_->end(), key) == accepted_->end())
    throw std::logic_error("case parser: kind '" + std::string(kind_) + "' has no key '" +
                           std::string(key) + "'");
  taken_.push_back(key);
  if (!has(key)) return nullptr;
  errors_.note_key_read(kind_, key);
  return &object_->find(key).value();
}

const json* ObjectReader::take(std::string_view key, Need need, std::string_view what) {
  const json* v = take(key);
  if (!v && object_ && need == Need::Required) error(key, "required: " + std::string(what));
  return v;
}

std::optional<double> ObjectReader::number(std::string_view key, const Range& range, Need need,
                                           std::string_view what) {
  const json* v = take(key, need, std::string(what) + " (" + number_expectation(range) + ")");
  return v ? read_number(*v, path_of(key), range, errors_) : std::nullopt;
}

std::optional<long long> ObjectReader::integer(std::string_view key, long long lo, long long hi,
                                               Need need, std::string_view what) {
  const json* v = take(key, need, what);
  return v ? read_integer(*v, path_of(key), lo, hi, errors_) : std::nullopt;
}

std::optional<bool> ObjectReader::boolean(std::string_view key, Need need, std::string_view what) {
  const json* v = take(key, need, what);
  return v ? read_boolean(*v, path_of(key), errors_) : std::nullopt;
}

std::optional<std::string> ObjectReader::string(std::string_view key, Need need,
                                                std::string_view what) {
  const json* v = take(key, need, what);
  return v ? read_string(*v, path_of(key), errors_) : std::nullopt;
}

std::optional<Vec3> ObjectReader::vec3(std::string_view key, const Range& range, Need need,
                                       std::string_view what) {
  const json* v = take(key, need, what);
  return v ? read_vec3(*v, path_of(key), range, errors_) : std::nullopt;
}

}  // namespace liqdem::case_json
