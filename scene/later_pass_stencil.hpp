#pragma once
// The stencil test of an object's later passes, so that under a stencil test they shade
// exactly the pixels its first pass drew.
//
// An object's later passes test depth EQUAL and write nothing but colour. With a stencil test
// on the first pass they must test stencil too (a coplanar surface drawn before can pass depth
// EQUAL where the first pass failed the stencil test), but against the value the first pass
// left, which its stencil ops may have changed: after EQUAL 1 with `"depth_pass": "INCR"` the
// pixels it drew hold 2. So the later test is chosen by what the first pass can leave, found
// by walking every value a pixel can hold before the object (the scene's clear value and what
// the objects drawn before it can make of it) through every sequence of the object's fragments
// at one pixel, each passing, failing the stencil test or failing the depth test (one fragment
// when no two of the object's triangles cover one pixel):
//
//   - where some fragment passed (the pixel holds the object's colour), the later test passes;
//   - where no fragment passed but one failed the stencil test, it fails.
//
// Where only depth failed, the depth EQUAL test decides, as for an object without stencil.
// The first test that meets both rules is taken, in this order: the first pass's own test
// (its ops leave the values it tests unchanged, such as all KEEP); EQUAL on the bits that every
// value a passing fragment leaves has in common; any function and reference on all bits or on
// the first test's value mask. The later test's ops are KEEP: it changes no stencil value. A
// chosen test of ALWAYS (after a first test of ALWAYS, which refuses nothing) is left off.

#include "compiler/plan.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace passplan::scene {

// The values a pixel of an s-bit stencil buffer may hold: a flag for each of 0 .. 2^s − 1.
using StencilValues = std::vector<bool>;

// Only `value`, of an s-bit buffer.
StencilValues only_stencil_value(std::uint32_t value, int bits);

// What the object's fragments at a pixel can leave of `before` under a pass with `stencil`
// (`before` itself without a stencil test).
StencilValues stencil_values_after(const plan::StencilState& stencil, int bits, const StencilValues& before,
                                   bool one_fragment_per_pixel);

struct LaterPassStencil {
    std::optional<plan::StencilState> state; // disabled when the first pass tests none; empty when no test meets both rules
    std::optional<std::uint32_t> witness;    // then: a value left both where it drew and where its test failed
};

// The later passes' stencil state when the first pass has `first` over an s-bit buffer whose
// pixels hold one of `before` when the object starts.
LaterPassStencil later_pass_stencil(const plan::StencilState& first, int bits, const StencilValues& before,
                                    bool one_fragment_per_pixel);

} // namespace passplan::scene
