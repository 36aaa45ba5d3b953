#pragma once
// The integer arithmetic of one GameCube/Wii TEV stage, channel by channel, as Dolphin's
// software renderer computes it (docs/targets.md, "GX TEV arithmetic"), for the GX TEV
// combiner model to compute exactly. A stage is (d ± lerp(a, b, c) + bias)·scale with a
// clamp, or a comparison; its inputs a, b and c are 8 bits, d is 11 bits signed, and the
// registers it writes hold −1024..1023 (or 0..255 when clamped).

#include <algorithm>
#include <array>
#include <cstdint>

namespace passplan::runtime::tev {

enum class Scale : std::uint8_t { One, Two, Four, Half };
enum class Bias : std::uint8_t { Zero, AddHalf, SubtractHalf }; // 0, +128, −128
// The colour and alpha combiners differ in how a subtraction rounds (below).
enum class Channel : std::uint8_t { Colour, Alpha };

struct StageOp {
    bool subtract = false;
    Bias bias = Bias::Zero;
    Scale scale = Scale::One;
    bool clamp = true; // to 0..255; otherwise to the register's −1024..1023
};

// What a stage reads of a register value: a, b and c its low 8 bits, d its low 11 bits as
// a signed number.
constexpr int input_8(int value) { return value & 0xFF; }
constexpr int input_11(int value) {
    value &= 0x7FF;
    return value >= 1024 ? value - 2048 : value;
}

// What leaves the last stage for blending: the register's low 8 bits.
constexpr std::uint8_t output_8(int value) { return std::uint8_t(value & 0xFF); }

// c as a weight in 256ths: 255 counts as 256, so that c = 255 selects b alone.
constexpr int weight_256(int c) { return c + (c >> 7); }

constexpr int bias_value(Bias bias) { return bias == Bias::AddHalf ? 128 : bias == Bias::SubtractHalf ? -128 : 0; }
constexpr int scale_factor(Scale scale) { return scale == Scale::Two ? 2 : scale == Scale::Four ? 4 : 1; }

// The register value a regular stage writes, from register values a, b, c and d.
//   p = a·(256 − w) + b·w with w = weight_256(c), times the scale (×1, ×2, ×4; ×1 for ½);
//   the rounding 128 is added (127 for a subtraction, none for ½), then 256ths are dropped:
//   t = ⌊(p·s + r)/256⌋. A colour subtraction negates t; an alpha one drops the 256ths of
//   the negated sum, ⌊−(p·s + r)/256⌋, one less unless p·s + r is a multiple of 256.
//   result = ((d + bias)·s ± t), halved (⌊/2⌋) for the scale ½, then clamped.
constexpr int combine(int a, int b, int c, int d, const StageOp& op, Channel channel) {
    a = input_8(a);
    b = input_8(b);
    d = input_11(d);
    const int w = weight_256(input_8(c));
    const int s = scale_factor(op.scale);
    const int rounding = op.scale == Scale::Half ? 0 : op.subtract ? 127 : 128;
    const int sum = (a * (256 - w) + b * w) * s + rounding;
    int term = sum >> 8;
    if (op.subtract) term = channel == Channel::Colour ? -term : (-sum) >> 8; // arithmetic shifts
    int result = (d + bias_value(op.bias)) * s + term;
    if (op.scale == Scale::Half) result >>= 1;
    return op.clamp ? std::clamp(result, 0, 255) : std::clamp(result, -1024, 1023);
}

// The comparison stages: d + (a ⋈ b ? c : 0), ⋈ being > or =. `a_key` and `b_key` are the
// numbers compared — one channel (R8, and per channel in RGB8 or A8), green·256 + red
// (GR16) or blue·65536 + green·256 + red (BGR24), each channel's low 8 bits.
constexpr int compare(int a_key, int b_key, bool greater, int c, int d, bool clamp) {
    const bool passes = greater ? a_key > b_key : a_key == b_key;
    const int result = input_11(d) + (passes ? input_8(c) : 0);
    return clamp ? std::clamp(result, 0, 255) : std::clamp(result, -1024, 1023);
}

// The konst fractions a stage may read instead of a konst colour: 1, 7/8, 3/4, … 1/8.
inline constexpr std::array<int, 8> konst_fractions = {255, 223, 191, 159, 128, 96, 64, 32};

} // namespace passplan::runtime::tev
