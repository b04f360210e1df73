#pragma once

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "formation/control/apf.hpp"
#include "formation/control/leader_follower.hpp"
#include "formation/control/self_organizing.hpp"
#include "formation/control/velocity_potential.hpp"

namespace formation::control {

/// A member that takes one of a few named values (an enum): its scenario
/// names in the enum's order, and how to read and write it.
template <class P>
struct ChoiceMember {
  std::span<const std::string_view> names;
  int (*get)(const P&);
  void (*set)(P&, int);
  const void* (*address)(const P&);
};

/// The ChoiceMember of enum member M, whose values are 0, 1, ... in the
/// order of `names`.
template <class P, class E, E P::*M>
constexpr ChoiceMember<P> choice_of(std::span<const std::string_view> names) {
  return {names, [](const P& p) { return static_cast<int>(p.*M); }, [](P& p, int i) { p.*M = static_cast<E>(i); },
          [](const P& p) -> const void* { return &(p.*M); }};
}

/// A member that is not a plain number, flag or choice (a list, a nested
/// mapping), read by its section's own code, or one set from elsewhere
/// than its section (ParamField::key empty). `type` says what it takes.
template <class P>
struct OtherMember {
  std::string_view type;
  const void* (*address)(const P&);
};

/// The OtherMember of member M.
template <class P, class T, T P::*M>
constexpr OtherMember<P> other_of(std::string_view type) {
  return {type, [](const P& p) -> const void* { return &(p.*M); }};
}

/// One member of a parameter struct: the scenario key that sets it, its
/// unit as typed in a file, a line of documentation, and the member.
/// Numbers are checked against [min, max] in the file's unit (min excluded
/// when min_exclusive) and stored times `scale` (degrees to radians).
/// Every member of the struct has a row (a test checks it), so a struct and
/// the keys that set it cannot drift apart; a member that no key of the
/// section sets has an empty key and says in `doc` where it comes from.
template <class P>
struct ParamField {
  std::string_view key;
  std::string_view unit;
  std::string_view doc;
  std::variant<double P::*, bool P::*, ChoiceMember<P>, OtherMember<P>> member;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  double scale = 1.0;

  /// The member's address in `p`: which member the row is.
  const void* address(const P& p) const {
    return std::visit(
        [&p](const auto& m) -> const void* {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_member_object_pointer_v<M>) {
            return &(p.*m);
          } else {
            return m.address(p);
          }
        },
        member);
  }
  /// Whether a scenario key of the section reads it (number, flag or choice).
  bool is_scalar_key() const { return !key.empty() && !std::holds_alternative<OtherMember<P>>(member); }
  /// The value in `p` as a scenario file spells it (in the file's unit);
  /// empty for an OtherMember.
  std::string value_text(const P& p) const {
    if (auto* d = std::get_if<double P::*>(&member)) {
      const double v = p.*(*d) / scale;
      // Round-trip exact for scale 1; radians back to degrees to 1e-9.
      return fmt::format("{}", scale == 1.0 ? v : std::round(v * 1e9) / 1e9);
    }
    if (auto* b = std::get_if<bool P::*>(&member)) return p.*(*b) ? "true" : "false";
    if (auto* c = std::get_if<ChoiceMember<P>>(&member)) {
      const int i = c->get(p);
      return i >= 0 && static_cast<std::size_t>(i) < c->names.size() ? std::string(c->names[i]) : std::string("?");
    }
    return {};
  }
  /// "number", "true | false", "a | b | c", or the OtherMember's type.
  std::string type_text() const {
    if (std::holds_alternative<double P::*>(member)) return "number";
    if (std::holds_alternative<bool P::*>(member)) return "true | false";
    if (auto* c = std::get_if<ChoiceMember<P>>(&member)) {
      std::string out;
      for (std::string_view n : c->names) out += (out.empty() ? "" : " | ") + std::string(n);
      return out;
    }
    return std::string(std::get<OtherMember<P>>(member).type);
  }
  /// The range of a number in words ("> 0", ">= 0 and <= 90"); empty otherwise.
  std::string range_text() const {
    if (!std::holds_alternative<double P::*>(member)) return {};
    // 1e6, not fmt's 1e+06.
    auto number = [](double v) {
      std::string t = fmt::format("{:g}", v);
      if (const auto e = t.find("e+"); e != std::string::npos) t.erase(e + 1, t[e + 2] == '0' ? 2 : 1);
      return t;
    };
    std::string out;
    if (std::isfinite(min)) out = fmt::format("{} {}", min_exclusive ? ">" : ">=", number(min));
    if (std::isfinite(max)) out += fmt::format("{}<= {}", out.empty() ? "" : " and ", number(max));
    return out;
  }
};

/// The keys of `controller.params` for type velocity_potential (also the
/// navigation of a formation's leader and of a swarm's members).
std::span<const ParamField<VelocityPotentialParams>> velocity_potential_fields();
/// The keys of `controller.params` for type apf.
std::span<const ParamField<ApfParams>> apf_fields();
/// The keys of `controller.follower` for type leader_follower.
std::span<const ParamField<LeaderFollowerParams>> leader_follower_fields();
/// The keys of `controller` itself for type self_organizing.
std::span<const ParamField<SelfOrganizingParams>> self_organizing_fields();

}  // namespace formation::control
