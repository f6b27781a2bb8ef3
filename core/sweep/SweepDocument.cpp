#include "core/sweep/SweepDocument.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <set>

namespace liqdem {

namespace {

using nlohmann::json;

constexpr std::size_t kMaxAxes = 8;

const std::vector<std::string>& keys_of(const std::string& kind) {
  for (const auto& k : sweep_object_kinds())
    if (k.name == kind) return k.keys;
  throw std::logic_error("no sweep object kind " + kind);
}

// Empty when key is one of kind's; else the "unknown key" message.
std::string unknown_key(const std::string& kind, const std::string& key) {
  const auto& keys = keys_of(kind);
  if (std::find(keys.begin(), keys.end(), key) != keys.end()) return {};
  std::string text = "unknown key \"" + key + "\"; allowed here:";
  for (std::size_t k = 0; k < keys.size(); ++k) text += (k ? ", \"" : " \"") + keys[k] + "\"";
  return text;
}

std::string escaped(const std::string& token) {
  std::string out;
  for (char c : token) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string joined(std::vector<CaseError> errors) {
  std::string text = "invalid sweep (" + std::to_string(errors.size()) + " errors)";
  for (const auto& e : errors) text += "\n  " + (e.path.empty() ? "(sweep)" : e.path) + ": " + e.message;
  return text;
}

std::string kind_of(const json& value) {
  switch (value.type()) {
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return "an integer";
    case json::value_t::number_float: return "a number";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    default: return "null";
  }
}

// Whether a value may stand where the base has `base`: the same JSON kind, and any number
// where the base has a non-integral number.
bool same_kind(const json& base, const json& value) {
  if (base.is_number_float()) return value.is_number();
  if (base.is_number_integer()) return value.is_number_integer();
  return base.type() == value.type();
}

// Tokens of a pointer already checked for syntax, unescaped (~1 is "/", ~0 is "~").
std::vector<std::string> tokens_of(const std::string& pointer) {
  std::vector<std::string> tokens;
  if (pointer.empty() || pointer[0] != '/') return tokens;
  for (std::size_t k = 0; k < pointer.size(); ++k) {
    if (pointer[k] == '/') {
      tokens.emplace_back();
    } else if (pointer[k] == '~' && k + 1 < pointer.size()) {
      tokens.back() += pointer[k + 1] == '1' ? '/' : '~';
      ++k;
    } else {
      tokens.back() += pointer[k];
    }
  }
  return tokens;
}

// Empty when the pointer can be used on the base case; otherwise what is wrong with it.
std::string check_place(const json& base, const std::string& pointer, const json** target) {
  *target = nullptr;
  if (pointer.empty() || pointer[0] != '/') {
    return "expected a JSON pointer into the case, starting with \"/\" (e.g. "
           "\"/stages/1/control/cyclic_stress_ratio\"), got \"" + pointer + "\"";
  }
  for (std::size_t k = 0; k < pointer.size(); ++k) {
    if (pointer[k] == '~' && (k + 1 == pointer.size() || (pointer[k + 1] != '0' && pointer[k + 1] != '1'))) {
      return "\"~\" in a JSON pointer must be followed by 0 or 1";
    }
  }
  const auto tokens = tokens_of(pointer);
  const json* here = &base;
  std::string walked;
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const auto& token = tokens[k];
    const bool last = k + 1 == tokens.size();
    if (here->is_object()) {
      const auto found = here->find(token);
      if (found == here->end()) {
        // A missing last key may be added (a default the base leaves out, e.g. a seed).
        if (last) return {};
        return "the base case has nothing at " + walked + "/" + escaped(token);
      }
      here = &*found;
    } else if (here->is_array()) {
      if (!std::regex_match(token, std::regex("0|[1-9][0-9]{0,8}")) ||
          std::stoul(token) >= here->size()) {
        return "the base case has no element " + walked + "/" + token + " (the array at " +
               (walked.empty() ? "/" : walked) + " has " + std::to_string(here->size()) + ")";
      }
      here = &(*here)[std::stoul(token)];
    } else {
      return "the base case's " + (walked.empty() ? std::string("/") : walked) + " is " +
             kind_of(*here) + ", which has no member \"" + token + "\"";
    }
    walked += "/" + escaped(token);
  }
  *target = here;
  return {};
}

bool is_under(const std::string& path, const std::string& pointer) {
  return path == pointer || (path.size() > pointer.size() && path.compare(0, pointer.size(), pointer) == 0 &&
                             path[pointer.size()] == '/');
}

std::string describe_child(const SweepChild& child, const std::vector<SweepAxis>& axes) {
  std::string text = "child " + std::to_string(child.index) + " (";
  for (std::size_t a = 0; a < axes.size(); ++a) {
    text += (a ? ", " : "") + axes[a].name + " = " + child.values[a].dump();
  }
  return text + ")";
}

struct ReadSweep {
  std::string name, description;
  json base;
  bool base_inline = true;
  std::string base_file;
  std::optional<json> start_from;
  std::vector<SweepAxis> axes;
  SweepCombine combine = SweepCombine::Product;
};

json read_base_file(const std::filesystem::path& file, std::vector<CaseError>& errors) {
  std::ifstream in(file);
  if (!in) {
    errors.push_back({"/base", "cannot read the base case file " + file.string()});
    return {};
  }
  try {
    auto base = json::parse(in);
    if (!base.is_object()) errors.push_back({"/base", file.string() + " is not a JSON object (a case)"});
    return base;
  } catch (const json::parse_error& error) {
    errors.push_back({"/base", file.string() + " is not JSON: " + error.what()});
    return {};
  }
}

// The document's own fields (not the children).
ReadSweep read_sweep(const json& sweep, const SweepOptions& options, std::vector<CaseError>& errors) {
  ReadSweep out;
  if (!sweep.is_object()) {
    errors.push_back({"", "a sweep is a JSON object with \"base\" and \"axes\""});
    return out;
  }
  for (const auto& [key, value] : sweep.items()) {
    if (const auto problem = unknown_key("sweep", key); !problem.empty()) errors.push_back({"/" + escaped(key), problem});
  }
  if (const auto v = sweep.find("format_version"); v != sweep.end() && (!v->is_number_integer() || *v != 1)) {
    errors.push_back({"/format_version", "expected 1 (the only version), got " + v->dump()});
  }
  for (const char* key : {"name", "description"}) {
    if (const auto v = sweep.find(key); v != sweep.end()) {
      if (!v->is_string()) errors.push_back({std::string("/") + key, "expected a string, got " + kind_of(*v)});
      else (std::string(key) == "name" ? out.name : out.description) = v->get<std::string>();
    }
  }
  if (!out.name.empty() && !std::regex_match(out.name, std::regex("[A-Za-z0-9_-]{1,64}"))) {
    errors.push_back({"/name", "expected 1-64 of A-Z a-z 0-9 _ -, got \"" + out.name + "\""});
  }
  if (const auto v = sweep.find("combine"); v != sweep.end()) {
    if (*v == sweep_combine_names()[0]) out.combine = SweepCombine::Product;
    else if (*v == sweep_combine_names()[1]) out.combine = SweepCombine::Zip;
    else errors.push_back({"/combine", "expected \"product\" or \"zip\", got " + v->dump()});
  }

  const auto base = sweep.find("base");
  if (base == sweep.end()) {
    errors.push_back({"/base", "required: the base case (an object, or the name of a case file)"});
  } else if (base->is_object()) {
    out.base = *base;
  } else if (base->is_string()) {
    out.base_inline = false;
    out.base_file = base->get<std::string>();
    if (!options.base_folder) {
      errors.push_back({"/base", "the daemon takes the base case inline, not a file name (liqdem sweep "
                                 "submit puts the file in)"});
    } else {
      std::filesystem::path file = out.base_file;
      if (file.is_relative()) file = *options.base_folder / file;
      out.base = read_base_file(file, errors);
    }
  } else {
    errors.push_back({"/base", "expected a case (object) or a case file name (string), got " + kind_of(*base)});
  }

  if (const auto v = sweep.find("start_from"); v != sweep.end()) {
    const bool one_key = v->is_object() && v->size() == 1;
    if (one_key && v->contains("job") && v->at("job").is_string()) {
      out.start_from = *v;
    } else if (one_key && v->contains("result") && v->at("result").is_string()) {
      std::filesystem::path file = v->at("result").get<std::string>();
      if (file.is_relative() && options.base_folder) file = *options.base_folder / file;
      out.start_from = json{{"result", file.string()}};
    } else {
      errors.push_back({"/start_from", "expected {\"job\": \"<id>\"} (a job whose result is the packed "
                                       "specimen) or {\"result\": \"<file.h5>\"}, got " + v->dump()});
    }
  }
  if (out.start_from && out.base.is_object()) out.base["start_from"] = *out.start_from;

  const auto axes = sweep.find("axes");
  if (axes == sweep.end()) {
    errors.push_back({"/axes", "required: at least one axis {\"pointer\", \"values\"}"});
    return out;
  }
  if (!axes->is_array() || axes->empty() || axes->size() > kMaxAxes) {
    errors.push_back({"/axes", "expected an array of 1 to " + std::to_string(kMaxAxes) + " axes, got " +
                                   (axes->is_array() ? std::to_string(axes->size()) + " axes" : kind_of(*axes))});
    return out;
  }
  std::map<std::string, std::size_t> names;
  for (std::size_t a = 0; a < axes->size(); ++a) {
    const auto& axis = (*axes)[a];
    const std::string at = "/axes/" + std::to_string(a);
    if (!axis.is_object()) {
      errors.push_back({at, "expected an axis {\"pointer\", \"values\", \"name\"}, got " + kind_of(axis)});
      continue;
    }
    for (const auto& [key, value] : axis.items()) {
      if (const auto problem = unknown_key("axis", key); !problem.empty()) errors.push_back({at + "/" + escaped(key), problem});
    }
    SweepAxis read;
    bool usable = true;
    const json* target = nullptr;
    const auto pointer = axis.find("pointer");
    if (pointer == axis.end() || !pointer->is_string()) {
      errors.push_back({at + "/pointer", pointer == axis.end() ? "required: a JSON pointer into the case"
                                                               : "expected a string, got " + kind_of(*pointer)});
      usable = false;
    } else {
      read.pointer = pointer->get<std::string>();
      if (out.base.is_object()) {
        if (const auto problem = check_place(out.base, read.pointer, &target); !problem.empty()) {
          errors.push_back({at + "/pointer", problem});
          usable = false;
        }
      }
    }
    const auto values = axis.find("values");
    if (values == axis.end() || !values->is_array() || values->empty()) {
      errors.push_back({at + "/values", values == axis.end() ? "required: a non-empty array of values"
                                        : values->is_array() ? "expected at least one value, got an empty array"
                                                             : "expected an array of values, got " + kind_of(*values)});
      usable = false;
    } else {
      for (std::size_t i = 0; i < values->size(); ++i) {
        const auto& value = (*values)[i];
        const std::string value_at = at + "/values/" + std::to_string(i);
        if (target && !same_kind(*target, value)) {
          errors.push_back({value_at, "expected " + kind_of(*target) + " like the base's " + read.pointer +
                                          " (" + target->dump() + "), got " + value.dump()});
          usable = false;
        }
        for (std::size_t j = 0; j < i; ++j) {
          if ((*values)[j] == value) {
            errors.push_back({value_at, "repeats value " + std::to_string(j) + " (" + value.dump() +
                                            "): two children would be the same"});
            usable = false;
          }
        }
      }
      read.values.assign(values->begin(), values->end());
    }
    if (const auto name = axis.find("name"); name != axis.end()) {
      if (!name->is_string() || !std::regex_match(name->get<std::string>(), std::regex("[A-Za-z0-9_-]{1,64}"))) {
        errors.push_back({at + "/name", "expected 1-64 of A-Z a-z 0-9 _ -, got " + name->dump()});
        usable = false;
      } else {
        read.name = name->get<std::string>();
      }
    } else if (const auto tokens = tokens_of(read.pointer); !tokens.empty()) {
      read.name = tokens.back();
    }
    if (!read.name.empty()) {
      if (const auto seen = names.find(read.name); seen != names.end()) {
        errors.push_back({at + "/name", "axis " + std::to_string(seen->second) + " is already named \"" +
                                            read.name + "\"; give each axis its own \"name\""});
        usable = false;
      } else {
        names[read.name] = a;
      }
    }
    for (std::size_t b = 0; b < out.axes.size() && !read.pointer.empty(); ++b) {
      const auto& other = out.axes[b].pointer;
      if (is_under(read.pointer, other) || is_under(other, read.pointer)) {
        errors.push_back({at + "/pointer", read.pointer + " overlaps axis " + std::to_string(b) + "'s " + other +
                                               ": each place of the case takes one axis"});
        usable = false;
      }
    }
    if (usable) out.axes.push_back(std::move(read));
    else out.axes.push_back(SweepAxis{});  // keeps the indices; the sweep is invalid anyway
  }
  if (out.combine == SweepCombine::Zip) {
    for (std::size_t a = 1; a < axes->size(); ++a) {
      const auto& first = (*axes)[0];
      const auto& axis = (*axes)[a];
      if (!first.is_object() || !axis.is_object() || !first.contains("values") || !axis.contains("values") ||
          !first["values"].is_array() || !axis["values"].is_array())
        continue;
      if (first["values"].size() != axis["values"].size()) {
        errors.push_back({"/axes/" + std::to_string(a) + "/values",
                          "zipped axes need equal lengths: axis 0 has " + std::to_string(first["values"].size()) +
                              " values, this one " + std::to_string(axis["values"].size())});
      }
    }
  }
  return out;
}

std::vector<SweepChild> expand(const ReadSweep& sweep) {
  std::vector<std::vector<std::size_t>> picks;
  if (sweep.combine == SweepCombine::Zip) {
    for (std::size_t i = 0; i < sweep.axes[0].values.size(); ++i) picks.emplace_back(sweep.axes.size(), i);
  } else {
    picks.emplace_back();
    for (const auto& axis : sweep.axes) {
      std::vector<std::vector<std::size_t>> longer;
      for (const auto& pick : picks) {
        for (std::size_t i = 0; i < axis.values.size(); ++i) {
          longer.push_back(pick);
          longer.back().push_back(i);
        }
      }
      picks = std::move(longer);
    }
  }
  std::vector<SweepChild> children;
  for (const auto& pick : picks) {
    SweepChild child;
    child.index = children.size();
    child.case_json = sweep.base;
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
      const auto& value = sweep.axes[a].values[pick[a]];
      child.values.push_back(value);
      child.case_json[json::json_pointer(sweep.axes[a].pointer)] = value;
    }
    children.push_back(std::move(child));
  }
  return children;
}

std::size_t pick_of(const SweepAxis& axis, const json& value) {
  for (std::size_t i = 0; i < axis.values.size(); ++i)
    if (axis.values[i] == value) return i;
  return 0;
}

// Leading stages that make the specimen: packing, and holds between or after packings.
std::size_t preparation_stage_count(const json& case_json) {
  const auto stages = case_json.find("stages");
  if (stages == case_json.end() || !stages->is_array()) return 0;
  // A type that is no string is "" here (value() would throw); the validation reports it.
  const auto type_at = [&](std::size_t i) {
    const json& stage = (*stages)[i];
    const auto type = stage.is_object() ? stage.find("type") : stage.end();
    return type != stage.end() && type->is_string() ? type->get<std::string>() : std::string();
  };
  std::size_t count = 0;
  while (count < stages->size() && (type_at(count) == "packing" || type_at(count) == "hold")) ++count;
  if (count == 0 || type_at(0) != "packing" || count == stages->size()) return 0;
  return count;
}

// Scene sources run on case time, which a split case would restart; such cases are not split.
bool has_case_time_sources(const json& case_json) {
  const auto* water = case_json.contains("scene") && case_json["scene"].is_object() && case_json["scene"].contains("water")
                          ? &case_json["scene"]["water"]
                          : nullptr;
  return water && water->is_object() && water->contains("sources") && !(*water)["sources"].empty();
}

void share_preparations(SweepPlan& plan) {
  const auto& first = plan.children.front().case_json;
  if (first.contains("start_from") || has_case_time_sources(first)) return;
  std::map<std::string, std::size_t> by_specimen;
  std::vector<SweepPreparation> preparations;
  std::vector<std::optional<std::size_t>> preparation_of;
  std::vector<json> run_cases;
  for (const auto& child : plan.children) {
    const auto count = preparation_stage_count(child.case_json);
    if (count == 0) return;
    // Sharing strips the particles' generation keys; a child without a particles object is not
    // shared, and its validation names what is wrong (found by the sweep fuzzer).
    const auto scene = child.case_json.find("scene");
    if (scene == child.case_json.end() || !scene->is_object() || !scene->contains("particles") ||
        !(*scene)["particles"].is_object())
      return;
    json preparation = child.case_json;
    auto& stages = preparation["stages"];
    stages.erase(stages.begin() + static_cast<std::ptrdiff_t>(count), stages.end());
    const auto key = preparation.dump();
    auto found = by_specimen.find(key);
    if (found == by_specimen.end()) {
      found = by_specimen.emplace(key, preparations.size()).first;
      preparation["name"] = (plan.name.empty() ? std::string("sweep") : plan.name) + "_specimen_" +
                            std::to_string(preparations.size());
      preparations.push_back({std::move(preparation), {}});
    }
    preparations[found->second].children.push_back(child.index);
    preparation_of.push_back(found->second);
    json run = child.case_json;
    auto& later = run["stages"];
    later.erase(later.begin(), later.begin() + static_cast<std::ptrdiff_t>(count));
    auto& particles = run["scene"]["particles"];
    for (const char* key : {"lattice", "radius", "seed"}) particles.erase(key);
    run["start_from"] = json{{"job", "preparation"}};
    run_cases.push_back(std::move(run));
  }
  if (preparations.size() >= plan.children.size()) return;
  plan.preparations = std::move(preparations);
  plan.preparation_of = std::move(preparation_of);
  plan.run_cases = std::move(run_cases);
}

// The child's error, pointing into the sweep: an axis's value when it lies at or under an axis's
// pointer, else the base.
CaseError child_error(const ReadSweep& sweep, const SweepChild& child, const CaseError& error) {
  std::string path;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    if (is_under(error.path, sweep.axes[a].pointer)) {
      path = "/axes/" + std::to_string(a) + "/values/" + std::to_string(pick_of(sweep.axes[a], child.values[a])) +
             error.path.substr(sweep.axes[a].pointer.size());
    }
  }
  if (path.empty()) path = sweep.base_inline ? "/base" + error.path : "/base";
  std::string where = sweep.base_inline || path != "/base" ? "" : " (in " + sweep.base_file + ")";
  return {path, describe_child(child, sweep.axes) + ", case " + (error.path.empty() ? "/" : error.path) + where +
                    ": " + error.message};
}

std::vector<CaseError> check_children(const ReadSweep& sweep, const SweepPlan& plan, const SweepOptions& options) {
  const auto validate = options.validate_case
                            ? options.validate_case
                            : [](const json& c) { return liqdem::validate_case(c); };
  std::vector<CaseError> errors;
  // Errors every child shares (a base invalid for all) are listed once, naming the first child.
  std::map<std::pair<std::string, std::string>, std::size_t> seen;
  std::vector<std::size_t> repeats;  // per error: how many more children had it
  const auto add = [&](const SweepChild& child, const CaseError& error, const std::string& part) {
    auto mapped = child_error(sweep, child, error);
    if (!part.empty()) mapped.message = part + " " + mapped.message;
    const auto key = std::make_pair(mapped.path, part + error.path + error.message);
    if (const auto found = seen.find(key); found != seen.end()) {
      ++repeats[found->second];
      return;
    }
    seen[key] = errors.size();
    repeats.push_back(0);
    errors.push_back(std::move(mapped));
  };
  const auto with_repeats = [&] {
    for (const auto& [key, at] : seen) {
      if (repeats[at] > 0) errors[at].message += " (the same in " + std::to_string(repeats[at]) + " more children)";
    }
    return errors;
  };
  for (const auto& child : plan.children) {
    for (const auto& error : validate(child.case_json)) add(child, error, "");
  }
  if (!errors.empty()) return with_repeats();
  // The split cases must be valid too: what runs is the preparation and the later stages.
  for (std::size_t p = 0; p < plan.preparations.size(); ++p) {
    const auto& child = plan.children[plan.preparations[p].children.front()];
    for (const auto& error : validate(plan.preparations[p].case_json)) add(child, error, "(its shared packing)");
  }
  for (const auto& child : plan.children) {
    if (!plan.preparation_of.empty()) {
      for (const auto& error : validate(plan.run_cases[child.index])) add(child, error, "(its stages after the packing)");
    }
  }
  return with_repeats();
}

SweepPlan build(const json& sweep, const SweepOptions& options, std::vector<CaseError>& errors) {
  const auto read = read_sweep(sweep, options, errors);
  SweepPlan plan;
  if (!errors.empty()) return plan;
  std::size_t count = read.combine == SweepCombine::Zip ? read.axes[0].values.size() : 1;
  for (const auto& axis : read.axes) {
    if (read.combine == SweepCombine::Product) count *= axis.values.size();
    if (count > options.max_children) {
      errors.push_back({"/axes", "the axes make more than " + std::to_string(options.max_children) +
                                     " children, the most one sweep may have"});
      return plan;
    }
  }
  plan.name = read.name;
  plan.description = read.description;
  plan.axes = read.axes;
  plan.children = expand(read);
  share_preparations(plan);
  errors = check_children(read, plan, options);
  return plan;
}

}  // namespace

const std::vector<SweepObjectKind>& sweep_object_kinds() {
  static const std::vector<SweepObjectKind> kinds{
      {"sweep", {"format_version", "name", "description", "base", "start_from", "axes", "combine"}},
      {"start_from", {"job", "result"}},
      {"axis", {"pointer", "values", "name"}}};
  return kinds;
}

const std::vector<std::string>& sweep_combine_names() {
  static const std::vector<std::string> names{"product", "zip"};
  return names;
}

SweepInvalid::SweepInvalid(std::vector<CaseError> errors)
    : std::invalid_argument(joined(errors)), errors_(std::move(errors)) {}

std::vector<CaseError> validate_sweep(const json& sweep, const SweepOptions& options) {
  std::vector<CaseError> errors;
  build(sweep, options, errors);
  return errors;
}

SweepPlan plan_sweep(const json& sweep, const SweepOptions& options) {
  std::vector<CaseError> errors;
  auto plan = build(sweep, options, errors);
  if (!errors.empty()) throw SweepInvalid(std::move(errors));
  return plan;
}

json inline_sweep_base(const json& sweep, const std::filesystem::path& folder) {
  if (!sweep.is_object() || !sweep.contains("base") || !sweep["base"].is_string()) return sweep;
  std::filesystem::path file = sweep["base"].get<std::string>();
  if (file.is_relative()) file = folder / file;
  std::vector<CaseError> errors;
  auto base = read_base_file(file, errors);
  if (!errors.empty()) throw SweepInvalid(std::move(errors));
  auto inlined = sweep;
  inlined["base"] = std::move(base);
  return inlined;
}

std::optional<std::size_t> torsion_stage_index(const json& case_json) {
  std::optional<std::size_t> found;
  const auto stages = case_json.find("stages");
  if (stages == case_json.end() || !stages->is_array()) return found;
  for (std::size_t k = 0; k < stages->size(); ++k) {
    if ((*stages)[k].is_object() && (*stages)[k].value("type", "") == "torsion_shear") found = k;
  }
  return found;
}

}  // namespace liqdem
