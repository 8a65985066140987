#pragma once
// Options schema: each Options struct declares each of its fields once — configuration key,
// member, unit, one-line doc and, for numbers, the allowed range of the value as written. The
// default is the member initializer. The declaration drives
//  * reading from any OptionSource (the layered experiment Config with its YAML files and
//    `--set`, or a plain key/value map such as SolverParams), with type and range checks whose
//    messages name the key and where it was set:
//      configs/sim2.yaml:14: key 'horizon.length': 101 is out of range [1, 100]
//  * the generated reference docs/configs.md (Describe(): type, default, range, unit, doc).
// A key the source does not have leaves the member at its default. Enum members are read
// through their name table (vantage/common/enum_names.h). Checks across fields are declared
// with Require(). The same declarations check a struct filled in C++ (Check(), which the
// structs' IsValid(std::string*) call), with messages that name the keys:
//   key 'horizon.length' = 0 is out of range [1, 100]
//
// Usage:
//   struct MyOptions { double weight = 0.5; int steps = 10; Fruit fruit = Fruit::kApple; };
//   const OptionSchema<MyOptions>& MySchema() {
//     static const OptionSchema<MyOptions> schema = OptionSchema<MyOptions>()
//         .Add({.key = "my.weight", .unit = "m", .doc = "the weight", .lo = 0.0}, &MyOptions::weight)
//         .Add({.key = "my.steps", .doc = "steps", .lo = 1, .hi = 100}, &MyOptions::steps)
//         .Add({.key = "my.fruit", .doc = "which fruit"}, &MyOptions::fruit);
//     return schema;
//   }
//   MyOptions o;
//   MapOptionSource src({{"my.steps", "20"}}, "--option");
//   VANTAGE_RETURN_IF_ERROR(MySchema().Read(src, &o));
//   VANTAGE_RETURN_IF_ERROR(src.CheckAllUsed());   // rejects keys no field declares
//   std::string error;
//   o.steps = 0;
//   MySchema().Check(o, &error);   // false: "key 'my.steps' = 0 is out of range [1, 100]"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "vantage/common/enum_names.h"
#include "vantage/common/option_spec.h"
#include "vantage/common/status.h"

namespace vantage {

// Where option values come from.
class OptionSource {
 public:
  virtual ~OptionSource() = default;
  // The value of `key`, or nullopt when the source does not set it.
  virtual std::optional<OptionValue> Get(const std::string& key) const = 0;
};

// A key/value map as a source. It remembers the keys asked for, so that CheckAllUsed() can
// reject the keys no declaration reads (typos, another planner's keys).
class MapOptionSource final : public OptionSource {
 public:
  // `values` must outlive the source; `where` names it in messages.
  MapOptionSource(const std::map<std::string, std::string>& values, std::string where)
      : values_(values), where_(std::move(where)) {}

  std::optional<OptionValue> Get(const std::string& key) const override {
    asked_.insert(key);
    const auto it = values_.find(key);
    if (it == values_.end()) return std::nullopt;
    return OptionValue{key, it->second, where_};
  }
  // InvalidArgument "<where>: unknown key 'k' (valid: a, b, ...)" for a key never asked for.
  Status CheckAllUsed() const {
    for (const auto& [key, value] : values_) {
      if (asked_.count(key) != 0) continue;
      std::string valid;
      for (const std::string& k : asked_) valid += (valid.empty() ? "" : ", ") + k;
      return Status::InvalidArgument(where_ + ": unknown key '" + key + "' (valid: " + valid + ")");
    }
    return Status::Ok();
  }

 private:
  const std::map<std::string, std::string>& values_;
  std::string where_;
  mutable std::set<std::string> asked_;
};

// The keys of another source under a prefix: Get("step") reads "solver.gd_step".
class PrefixedOptionSource final : public OptionSource {
 public:
  // `base` must outlive this source.
  PrefixedOptionSource(const OptionSource& base, std::string prefix)
      : base_(base), prefix_(std::move(prefix)) {}
  std::optional<OptionValue> Get(const std::string& key) const override {
    return base_.Get(prefix_ + key);
  }

 private:
  const OptionSource& base_;
  std::string prefix_;
};

// The value types of options, as configuration files know them.
enum class OptionType { kBool, kInt, kReal, kString };

// One declaration, as the generated reference shows it (OptionSchema::Describe).
struct OptionInfo {
  std::string key{};
  OptionType type = OptionType::kReal;
  std::string choices;       // enums and choice strings: "a | b | c"; empty otherwise
  std::string default_text;  // the member initializer, as it would be written
  std::string range;         // "[lo, hi]" for numbers with a bound; empty otherwise
  std::string unit;
  std::string doc;
};


template <typename S>
class OptionSchema {
 public:
  struct Field {
    OptionSpec spec;
    OptionType type = OptionType::kReal;
    std::string choices;                                  // "a | b | c" or empty
    std::function<Status(S*, const OptionValue&)> read;   // parse, check, store
    std::function<std::string(const S&)> show;            // the member as it would be written
    // The member's problem (non-finite, out of range), or empty when it is valid.
    std::function<std::string(const S&)> check = [](const S&) { return std::string(); };
  };

  // A field of type double, an integer type, bool, a NamedEnum or std::string (any text).
  template <typename T>
  OptionSchema& Add(const OptionSpec& spec, T S::*member) {
    Field f;
    f.spec = spec;
    if constexpr (std::is_same_v<T, bool>) {
      SetBool(member, &f);
    } else if constexpr (std::is_same_v<T, double>) {
      SetReal(member, &f);
    } else if constexpr (std::is_integral_v<T>) {
      SetInteger(member, &f);
    } else if constexpr (NamedEnum<T>) {
      SetEnum(member, &f);
    } else {
      static_assert(std::is_same_v<T, std::string>, "unsupported option type");
      f.type = OptionType::kString;
      f.read = [member](S* s, const OptionValue& v) {
        s->*member = v.text;
        return Status::Ok();
      };
      f.show = [member](const S& s) { return s.*member; };
    }
    fields_.push_back(std::move(f));
    return *this;
  }

  // A string restricted to `allowed` (e.g. names an external library defines).
  OptionSchema& AddChoice(const OptionSpec& spec, std::string S::*member,
                          const std::vector<std::string>& allowed) {
    Field f;
    f.spec = spec;
    f.type = OptionType::kString;
    std::string list;
    for (const std::string& a : allowed) f.choices += (f.choices.empty() ? "" : " | ") + a;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    f.read = [member, allowed, list](S* s, const OptionValue& v) {
      for (const std::string& a : allowed) {
        if (v.text == a) {
          s->*member = a;
          return Status::Ok();
        }
      }
      return options_internal::Bad(v, "'" + v.text + "' is not one of: " + list);
    };
    f.show = [member](const S& s) { return s.*member; };
    f.check = [member, allowed, list](const S& s) {
      for (const std::string& a : allowed) {
        if (s.*member == a) return std::string();
      }
      return "is not one of: " + list;
    };
    fields_.push_back(std::move(f));
    return *this;
  }

  // The fields of a nested struct's schema, reading into `member`, their keys prefixed by
  // `key_prefix` (GimbalOptions' "min_yaw_deg" as the planner's "planner.min_yaw_deg").
  template <typename C>
  OptionSchema& Include(C S::*member, const OptionSchema<C>& sub, const std::string& key_prefix = "") {
    for (const auto& g : sub.fields()) {
      Field f;
      f.spec = g.spec;
      f.spec.key = key_prefix + g.spec.key;
      f.type = g.type;
      f.choices = g.choices;
      f.read = [member, r = g.read](S* s, const OptionValue& v) { return r(&(s->*member), v); };
      f.show = [member, sh = g.show](const S& s) { return sh(s.*member); };
      f.check = [member, c = g.check](const S& s) { return c(s.*member); };
      fields_.push_back(std::move(f));
    }
    for (const auto& r : sub.requirements()) {
      std::vector<std::string> keys;
      for (const std::string& k : r.keys) keys.push_back(key_prefix + k);
      requirements_.push_back(
          {std::move(keys), r.requirement, [member, h = r.holds](const S& s) { return h(s.*member); }});
    }
    return *this;
  }

  // A requirement across fields, e.g. min <= max: `holds` is checked after Read() has read
  // every key, and its failure names `keys` (declared keys of this schema), their values and
  // where the first of them that the source sets was set (list the rule's subject first):
  //   configs/x.yaml:7: keys 'gimbal.min_pitch_deg' = 30, 'gimbal.max_pitch_deg' = 10: min <= max
  // Requirements of an included schema come along with its fields. A requirement on members
  // no key sets (derived values, the mount from the world) has no keys; its message is the rule.
  OptionSchema& Require(std::vector<std::string> keys, std::string requirement,
                        std::function<bool(const S&)> holds) {
    requirements_.push_back({std::move(keys), std::move(requirement), std::move(holds)});
    return *this;
  }

  // Reads every declared key `source` sets into *out (the others keep their value); the first
  // malformed or out-of-range value, or the first requirement that fails, is an
  // InvalidArgument naming the key(s) and where they were set.
  Status Read(const OptionSource& source, S* out) const {
    for (const Field& f : fields_) {
      const std::optional<OptionValue> v = source.Get(f.spec.key);
      if (v) VANTAGE_RETURN_IF_ERROR(f.read(out, *v));
    }
    for (const Requirement& r : requirements_) {
      if (!r.holds(*out)) return RequirementFailure(r, source, *out);
    }
    return Status::Ok();
  }

  // Checks a struct filled in C++ against the declarations: each numeric member finite (or
  // +inf where 0 means unlimited) and in its range, converted to the key's unit, then every
  // requirement. On failure returns false with *error (when not null) naming the key:
  //   key 'sampling.n_sp' = 3: N_SP must be even (samples symmetric about the motion)
  bool Check(const S& s, std::string* error) const {
    for (const Field& f : fields_) {
      const std::string problem = f.check(s);
      if (problem.empty()) continue;
      if (error != nullptr) *error = "key '" + f.spec.key + "' = " + f.show(s) + " " + problem;
      return false;
    }
    for (const Requirement& r : requirements_) {
      if (r.holds(s)) continue;
      if (error != nullptr) *error = KeysText(r, nullptr, s, nullptr) + r.requirement;
      return false;
    }
    return true;
  }

  // The declarations with the defaults of `defaults`, keys prefixed by `key_prefix`.
  std::vector<OptionInfo> Describe(const std::string& key_prefix = "", const S& defaults = S{}) const {
    std::vector<OptionInfo> out;
    for (const Field& f : fields_) {
      OptionInfo i;
      i.key = key_prefix + f.spec.key;
      i.type = f.type;
      i.choices = f.choices;
      i.default_text = f.show(defaults);
      if (std::isfinite(f.spec.lo) || std::isfinite(f.spec.hi)) {
        i.range = options_internal::RangeText(f.spec);
      }
      i.unit = f.spec.unit;
      i.doc = f.spec.doc;
      out.push_back(std::move(i));
    }
    return out;
  }

  struct Requirement {
    std::vector<std::string> keys;
    std::string requirement;
    std::function<bool(const S&)> holds;
  };

  const std::vector<Field>& fields() const { return fields_; }
  const std::vector<Requirement>& requirements() const { return requirements_; }

 private:
  // The parse, show and check functions of one field type (Add).
  static void SetBool(bool S::*member, Field* f) {
    f->type = OptionType::kBool;
    f->read = [member](S* s, const OptionValue& v) {
      bool b = false;
      if (!options_internal::ParseBool(v.text, &b)) {
        return options_internal::Bad(v, "expected a boolean, got '" + v.text + "'");
      }
      s->*member = b;
      return Status::Ok();
    };
    f->show = [member](const S& s) { return std::string(s.*member ? "true" : "false"); };
  }
  static void SetReal(double S::*member, Field* f) {
    const OptionSpec sp = f->spec;
    f->type = OptionType::kReal;
    f->read = [member, sp](S* s, const OptionValue& v) {
      double d = 0.0;
      if (!options_internal::ParseReal(v.text, &d)) {
        return options_internal::Bad(v, "expected a real number, got '" + v.text + "'");
      }
      if (!options_internal::InRange(sp, d)) {
        return options_internal::Bad(
            v, v.text + " is out of range " + options_internal::RangeText(sp));
      }
      if (sp.zero_is_unlimited && d == 0.0) {
        s->*member = std::numeric_limits<double>::infinity();
      } else {
        s->*member = sp.scale == 1.0 ? d : d * sp.scale;
      }
      return Status::Ok();
    };
    f->show = [member, sp](const S& s) {
      const double m = s.*member;
      if (sp.zero_is_unlimited && std::isinf(m)) return std::string("0");
      return sp.scale == 1.0 ? options_internal::FormatReal(m)
                             : options_internal::FormatScaled(m / sp.scale);
    };
    f->check = [member, sp](const S& s) { return options_internal::RealProblem(sp, s.*member); };
  }
  template <typename T>
  static void SetInteger(T S::*member, Field* f) {
    const OptionSpec sp = f->spec;
    f->type = OptionType::kInt;
    f->read = [member, sp](S* s, const OptionValue& v) {
      T i{};
      if (!options_internal::ParseInteger(v.text, &i)) {
        return options_internal::Bad(
            v, std::string(std::is_signed_v<T> ? "expected an integer" : "expected a non-negative integer") +
                   ", got '" + v.text + "'");
      }
      if (!options_internal::InRange(sp, static_cast<double>(i))) {
        return options_internal::Bad(
            v, v.text + " is out of range " + options_internal::RangeText(sp));
      }
      s->*member = i;
      return Status::Ok();
    };
    f->show = [member](const S& s) { return std::to_string(s.*member); };
    f->check = [member, sp](const S& s) {
      return options_internal::InRange(sp, static_cast<double>(s.*member))
                 ? std::string()
                 : "is out of range " + options_internal::RangeText(sp);
    };
  }
  template <typename T>
  static void SetEnum(T S::*member, Field* f) {
    f->type = OptionType::kString;
    f->choices = NameList<T>(" | ");
    f->read = [member](S* s, const OptionValue& v) {
      const std::optional<T> e = Parse<T>(v.text);
      if (!e) return options_internal::Bad(v, "'" + v.text + "' is not one of: " + NameList<T>());
      s->*member = *e;
      return Status::Ok();
    };
    f->show = [member](const S& s) { return std::string(Name(s.*member)); };
  }

  // "key 'a' = 1: " or "keys 'a' = 1, 'b' = 2: " (empty for a requirement without keys), the
  // keys as `source` spells them (when given); *where is the first set key's origin.
  std::string KeysText(const Requirement& r, const OptionSource* source, const S& s,
                       std::string* where) const {
    if (r.keys.empty()) return "";
    std::string keys = r.keys.size() == 1 ? "key " : "keys ";
    for (size_t i = 0; i < r.keys.size(); ++i) {
      const std::string& key = r.keys[i];
      const Field* field = nullptr;
      for (const Field& f : fields_) {
        if (f.spec.key == key) field = &f;
      }
      // The key as the source spells it (a YAML source adds its path: "world.background").
      std::string spelled = key;
      if (const std::optional<OptionValue> v = source ? source->Get(key) : std::nullopt) {
        if (where != nullptr && where->empty()) *where = v->where;  // the rule's subject
        spelled = v->key;
      }
      keys += (i == 0 ? "'" : ", '") + spelled + "'";
      if (field != nullptr) keys += " = " + field->show(s);
    }
    return keys + ": ";
  }

  Status RequirementFailure(const Requirement& r, const OptionSource& source, const S& s) const {
    std::string where;
    const std::string keys = KeysText(r, &source, s, &where);
    return Status::InvalidArgument((where.empty() ? "defaults" : where) + ": " + keys +
                                   r.requirement);
  }

  std::vector<Field> fields_;
  std::vector<Requirement> requirements_;
};

}  // namespace vantage
