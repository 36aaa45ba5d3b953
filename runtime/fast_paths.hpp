#pragma once
// Whole-pass fast paths, as pixman's fast_path tables: a few pass shapes that plans use all
// the time run fused on interleaved pixels instead of through the general stage list.
//
// A shape matches only where it computes the same codes as the general path (formats of 8-bit
// channels: rgba8888, rgb888, l8, a8, under every rounding model's product, OVER under exact
// and truncate; the other formats under exact and truncate without OVER, and the narrow ones
// undithered; RGBA textures, no tests, no masks), so the table is purely a speed-up: tests/runtime/fast_paths_test.cpp runs both paths and compares the bytes. The
// pixels go through lanes::fused_pass (lane_kernels.hpp), the tail one by one here.
//
// Shapes: unit 0 REPLACE(T0), optionally unit 1 MODULATE(T1, PREVIOUS) on both halves, then
// no blending, ADD (ONE, ONE) or OVER (SRC_ALPHA, ONE_MINUS_SRC_ALPHA).
//
// Every other pass of the integer models that has the shape of a register program runs as one
// (register_programs.hpp).

#include "compiler/plan.hpp"
#include "runtime/combine.hpp"
#include "runtime/image.hpp"
#include "runtime/lane_kernels.hpp"
#include "runtime/register_kernels.hpp"
#include "runtime/span.hpp"

#include <array>
#include <optional>
#include <span>

namespace passplan::runtime {

using FastBlend = lanes::FusedBlend;

struct FastPathContext {
    const Texture* first = nullptr;
    const Texture* second = nullptr; // null: no MODULATE unit
    Framebuffer* framebuffer = nullptr;
    FastBlend blend = FastBlend::None;
    bool previous_first = true; // MODULATE reads PREVIOUS as its first argument
    unsigned writes = 15; // bit c: the format stores channel c
    bool luminance = false; // l8: the red result goes to r, g and b
    // Formats of other codes (lanes::FusedPixels): narrow codes of levels[c] levels in
    // bytes, 16-bit codes, or floats.
    enum class Codes : std::uint8_t { Bytes8, Narrow, Words, Floats } codes = Codes::Bytes8;
    std::uint16_t levels[4] = {};
    // Unit 1 in general instead of MODULATE (lanes::FusedUnit), when `general`.
    lanes::FusedUnit unit;
    bool general = false;
    lanes::FusedFactors factors; // FastBlend::General
    // A register program instead: the program and each unit's texture (null: none).
    lanes::RegisterProgram program;
    std::array<const Texture*, max_texture_units> unit_textures{};
};

// What the executor knows about a compiled pass, for matching.
struct PassShape {
    const plan::Pass* pass = nullptr;
    std::span<const UnitProgram> units;       // resolved, unit 0 first
    std::span<const Texture* const> textures; // per unit, null without texture
    std::span<const std::optional<TextureFormat>> base_formats; // per unit, as the plan binds it
    RoundingModel model = RoundingModel::Exact;
    bool dither = false;
    bool tests_active = false; // scissor, alpha, stencil or depth test in effect
    const PrimaryContext* primary = nullptr; // the pass's primary colour
};

// The fused stage for this pass, if one matches; it fills `context`.
std::optional<Stage> find_fast_path(const PassShape& shape, Framebuffer& framebuffer, FastPathContext& context);

} // namespace passplan::runtime
