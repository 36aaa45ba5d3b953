#pragma once
// A whole full-screen pass in SIMD registers: every texture unit, the blend and the store of
// one vector of pixels computed without leaving the registers, on the instruction set
// lane_kernels.hpp chose (Highway's dynamic dispatch).
//
// A RegisterProgram is a pass resolved once (fast_paths.hpp builds it): its units, each a
// COMBINE function on both halves with any scale, operands and DOT3, whose arguments are a
// unit's texel, the unit's constant, the pass's constant primary colour, or PREVIOUS (unit
// 0's PREVIOUS is that primary colour); then no blending, ONE + ONE, or (8-bit formats) any blend equation with
// any factors; then the store into the framebuffer's format: codes of 1..8 bits in bytes,
// 16-bit codes, or floats. Each step computes what the stage list computes (combine.hpp,
// blend.hpp, pixel_convert.hpp): tests/runtime/fast_paths_test.cpp and
// tests/runtime/all_paths_test.cpp compare the bytes on every instruction set.

#include "compiler/gl_enums.hpp"
#include "runtime/span.hpp"

#include <cstdint>

namespace passplan::runtime::lanes {

enum class RegisterSource : std::uint8_t { Texel, Constant, Primary, Previous };

struct RegisterArgument {
    RegisterSource source = RegisterSource::Previous;
    std::uint8_t unit = 0; // whose texel, for Texel
    CombineOperand operand = CombineOperand::SrcColor;
};

struct RegisterHalf {
    CombineFunction function = CombineFunction::Modulate;
    int shift = 0; // log2 of the scale
    RegisterArgument arguments[3];
};

struct RegisterUnit {
    RegisterHalf rgb;
    RegisterHalf alpha;              // not evaluated after DOT3_RGBA
    std::uint16_t constant[4] = {}; // TEXTURE_ENV_COLOR
};

// Where the result goes: codes in bytes (every format but rgba16 and float32), 16-bit codes,
// or floats.
enum class RegisterStore : std::uint8_t { Bytes, Words, Floats };

// What the kernel reads, derived from the rest once (prepare_register_program). The kernel
// keeps pixels interleaved, one channel of one pixel per 16-bit lane, so no transposes are
// needed; every value a vector of pixels needs lives in a slot (one vector), a unit's
// argument or a blend factor names the slot its colour channels read and the slot its alpha
// reads, whether the colour channels read that slot's alpha instead (a shuffle inside each
// pixel), and each half's complement (1 − x as an exclusive or with 255).
struct RegisterOperand {
    std::uint8_t colour_slot = 0;
    std::uint8_t alpha_slot = 0;
    bool broadcast_alpha = false; // the colour channels read the slot's alpha
    // Per channel (r, g, b, a) of two pixels, as the kernel loads it: 255 for 1 − x.
    std::uint16_t complement[8] = {};
    bool complemented = false; // any of them is 255
};
struct RegisterUnitSteps {
    bool skipped = false; // REPLACE of one slot as it is: the result is that slot
    std::uint8_t output = 0;
    RegisterOperand arguments[3]; // colour half and alpha half together
};
namespace register_slots {
inline constexpr int texel = 0;                             // + unit
inline constexpr int primary = max_texture_units;            // the primary colour
inline constexpr int constant = primary + 1;                 // + unit: TEXTURE_ENV_COLOR
inline constexpr int result = constant + max_texture_units;  // + 0, 1: the units' results in turn
inline constexpr int destination = result + 2;               // the framebuffer's 8-bit values
inline constexpr int blend_constant = destination + 1;
inline constexpr int zero = blend_constant + 1;
inline constexpr int saturate = zero + 1;                    // min(As, 1 − Ad) (SRC_ALPHA_SATURATE)
inline constexpr int count = saturate + 1;
} // namespace register_slots

struct RegisterProgram {
    RoundingModel model = RoundingModel::Exact; // exact, truncate or swrast
    int unit_count = 0;
    RegisterUnit units[max_texture_units];
    TextureFormat texel_formats[max_texture_units] = {}; // base format of each sampled unit's texture
    unsigned sampled = 0;                                 // bit u: unit u samples a texture
    std::uint16_t primary[4] = {255, 255, 255, 255};      // PRIMARY_COLOR, and PREVIOUS of unit 0
    bool blending = false;
    BlendEquation equation[2] = {BlendEquation::Add, BlendEquation::Add}; // [0] RGB, [1] alpha
    BlendFactor source_factor[2] = {BlendFactor::One, BlendFactor::One};
    BlendFactor destination_factor[2] = {BlendFactor::Zero, BlendFactor::Zero};
    std::uint16_t blend_constant[4] = {};
    RegisterStore store = RegisterStore::Bytes;
    int bits[4] = {8, 8, 8, 8}; // per channel; 0: not stored (reads as alpha 1, colour 0)
    bool luminance = false;     // the red result goes to r, g and b

    // Derived by prepare_register_program.
    RegisterUnitSteps steps[max_texture_units];
    std::uint8_t fragment = register_slots::primary; // the slot of the fragment colour
    RegisterOperand source_factor_operand, destination_factor_operand;
    bool saturates = false; // a factor is SRC_ALPHA_SATURATE
};

// Fills the derived part of `program` from the rest.
void prepare_register_program(RegisterProgram& program);

// One row of a pass: unit u's texels (interleaved RGBA8, null when it samples none), the
// framebuffer's codes or floats under the row (4 per pixel), and the pixel count.
struct RegisterSpan {
    const std::uint8_t* texels[max_texture_units] = {};
    void* destination = nullptr;
    int count = 0;
};

// Runs `program` over every pixel of `span` (the last partial vector through a padded copy).
void run_register_program(const RegisterProgram& program, const RegisterSpan& span);

} // namespace passplan::runtime::lanes
