#pragma once

// The members of an aggregate without naming them: how many it has and
// where each is, so a test can check that a table of its members misses
// none. Works for aggregates of up to 24 members with no base class.

#include <cstddef>
#include <vector>

namespace formation::test {

namespace detail {
// Converts to any member type; only ever used unevaluated.
struct AnyMember {
  template <class T>
  operator T&() const&&;
};

template <class T, class... A>
constexpr std::size_t member_count() {
  if constexpr (requires { T{A{}..., AnyMember{}}; }) {
    return member_count<T, A..., AnyMember>();
  } else {
    return sizeof...(A);
  }
}
}  // namespace detail

/// The number of members of aggregate T.
template <class T>
constexpr std::size_t member_count() {
  return detail::member_count<T>();
}

/// The address of every member of t, in declaration order.
template <class T>
std::vector<const void*> member_addresses(const T& t) {
  constexpr std::size_t n = member_count<T>();
  if constexpr (n == 1) {
    const auto& [m0] = t;
    return {&m0};
  } else if constexpr (n == 2) {
    const auto& [m0, m1] = t;
    return {&m0, &m1};
  } else if constexpr (n == 3) {
    const auto& [m0, m1, m2] = t;
    return {&m0, &m1, &m2};
  } else if constexpr (n == 4) {
    const auto& [m0, m1, m2, m3] = t;
    return {&m0, &m1, &m2, &m3};
  } else if constexpr (n == 5) {
    const auto& [m0, m1, m2, m3, m4] = t;
    return {&m0, &m1, &m2, &m3, &m4};
  } else if constexpr (n == 6) {
    const auto& [m0, m1, m2, m3, m4, m5] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5};
  } else if constexpr (n == 7) {
    const auto& [m0, m1, m2, m3, m4, m5, m6] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6};
  } else if constexpr (n == 8) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7};
  } else if constexpr (n == 9) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7, &m8};
  } else if constexpr (n == 10) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7, &m8, &m9};
  } else if constexpr (n == 11) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7, &m8, &m9, &m10};
  } else if constexpr (n == 12) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7, &m8, &m9, &m10, &m11};
  } else if constexpr (n == 13) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7, &m8, &m9, &m10, &m11, &m12};
  } else if constexpr (n == 14) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7, &m8, &m9, &m10, &m11, &m12, &m13};
  } else if constexpr (n == 15) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7, &m8, &m9, &m10, &m11, &m12, &m13, &m14};
  } else if constexpr (n == 16) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14, m15] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7, &m8, &m9, &m10, &m11, &m12, &m13, &m14, &m15};
  } else if constexpr (n == 17) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14, m15, m16] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7, &m8, &m9, &m10, &m11, &m12, &m13, &m14, &m15, &m16};
  } else if constexpr (n == 18) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14, m15, m16, m17] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7, &m8, &m9, &m10, &m11, &m12, &m13, &m14, &m15, &m16, &m17};
  } else if constexpr (n == 19) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14, m15, m16, m17, m18] = t;
    return {&m0, &m1, &m2, &m3, &m4, &m5, &m6, &m7, &m8, &m9, &m10, &m11, &m12, &m13, &m14, &m15, &m16, &m17, &m18};
  } else if constexpr (n == 20) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14, m15, m16, m17, m18, m19] = t;
    return {&m0,  &m1,  &m2,  &m3,  &m4,  &m5,  &m6,  &m7,  &m8,  &m9,
            &m10, &m11, &m12, &m13, &m14, &m15, &m16, &m17, &m18, &m19};
  } else if constexpr (n == 21) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14, m15, m16, m17, m18, m19, m20] = t;
    return {&m0,  &m1,  &m2,  &m3,  &m4,  &m5,  &m6,  &m7,  &m8,  &m9, &m10,
            &m11, &m12, &m13, &m14, &m15, &m16, &m17, &m18, &m19, &m20};
  } else if constexpr (n == 22) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14, m15, m16, m17, m18, m19, m20, m21] =
        t;
    return {&m0,  &m1,  &m2,  &m3,  &m4,  &m5,  &m6,  &m7,  &m8,  &m9,  &m10,
            &m11, &m12, &m13, &m14, &m15, &m16, &m17, &m18, &m19, &m20, &m21};
  } else if constexpr (n == 23) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14, m15, m16, m17, m18, m19, m20, m21,
                 m22] = t;
    return {&m0,  &m1,  &m2,  &m3,  &m4,  &m5,  &m6,  &m7,  &m8,  &m9,  &m10, &m11,
            &m12, &m13, &m14, &m15, &m16, &m17, &m18, &m19, &m20, &m21, &m22};
  } else if constexpr (n == 24) {
    const auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14, m15, m16, m17, m18, m19, m20, m21,
                 m22, m23] = t;
    return {&m0,  &m1,  &m2,  &m3,  &m4,  &m5,  &m6,  &m7,  &m8,  &m9,  &m10, &m11,
            &m12, &m13, &m14, &m15, &m16, &m17, &m18, &m19, &m20, &m21, &m22, &m23};
  } else {
    static_assert(n <= 24, "extend member_addresses");
    return {};
  }
}

}  // namespace formation::test
