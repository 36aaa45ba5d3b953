#pragma once
// The integer arithmetic of the 3DS PICA200's texture combiner and blender, channel by
// channel, as Citra's software renderer computes it (docs/targets.md, "PICA200 arithmetic"),
// for the PICA200 combiner model to compute exactly. Six stages run in a row; each forms one
// operation of three 8-bit arguments per channel, multiplies the result by its scale, and may
// update the combiner buffer that later stages read.

#include <algorithm>
#include <array>
#include <cstdint>

namespace passplan::runtime::pica {

enum class Operation : std::uint8_t {
    Replace,
    Modulate,
    Add,
    AddSigned,
    Interpolate,
    Subtract,
    Dot3Rgb,
    Dot3Rgba,
    MultiplyAdd, // a·b + c
    AddMultiply, // (a + b)·c
};

enum class Equation : std::uint8_t { Add, Subtract, ReverseSubtract, Min, Max };

// a/b rounded toward zero, as C's integer division rounds (the DOT3 terms may be negative).
constexpr int divide_toward_zero(int a, int b) { return a / b; }

// One channel of an operation other than DOT3, from the arguments a, b and c after their
// operand (the channel, or 255 minus it). Every division by 255 drops the remainder.
constexpr int combine(Operation operation, int a, int b, int c) {
    switch (operation) {
    case Operation::Replace: return a;
    case Operation::Modulate: return a * b / 255;
    case Operation::Add: return std::min(255, a + b);
    case Operation::AddSigned: return std::clamp(a + b - 128, 0, 255);
    case Operation::Interpolate: return (a * c + b * (255 - c)) / 255;
    case Operation::Subtract: return std::max(0, a - b);
    case Operation::MultiplyAdd: return std::min(255, (a * b + 255 * c) / 255);
    case Operation::AddMultiply: return std::min(255, a + b) * c / 255;
    case Operation::Dot3Rgb:
    case Operation::Dot3Rgba: break; // dot3() reads three channels
    }
    return 0;
}

// One channel's DOT3 term: (2a − 255)(2b − 255), plus 128, over 256 rounded toward zero.
constexpr int dot3_term(int a, int b) { return divide_toward_zero((2 * a - 255) * (2 * b - 255) + 128, 256); }

// DOT3 of the red, green and blue of the first two arguments: the three terms summed and
// clamped to 0..255, the same in every colour channel (and in alpha for DOT3_RGBA).
constexpr int dot3(const std::array<int, 3>& a, const std::array<int, 3>& b) {
    return std::clamp(dot3_term(a[0], b[0]) + dot3_term(a[1], b[1]) + dot3_term(a[2], b[2]), 0, 255);
}

// What a stage writes: its operation's result times its scale (1, 2 or 4), at most 255.
constexpr int scaled(int value, int scale) { return std::min(255, value * scale); }

// One channel of the blender: s·S and d·D formed exactly, combined by the equation, divided
// by 255 toward zero and clamped to 0..255. MIN and MAX compare the two products, factors
// included.
constexpr int blend(Equation equation, int s, int source_factor, int d, int destination_factor) {
    const int source = s * source_factor, destination = d * destination_factor;
    int result = 0;
    switch (equation) {
    case Equation::Add: result = (source + destination) / 255; break;
    case Equation::Subtract: result = divide_toward_zero(source - destination, 255); break;
    case Equation::ReverseSubtract: result = divide_toward_zero(destination - source, 255); break;
    case Equation::Min: result = std::min(source, destination) / 255; break;
    case Equation::Max: result = std::max(source, destination) / 255; break;
    }
    return std::clamp(result, 0, 255);
}

// The combiner buffer (PREVIOUS_BUFFER) lags a stage behind its updates: stage 0 reads 0,
// stage 1 reads the buffer's initial colour, and stage i ≥ 2 reads the output of the last
// stage before i − 1 that updated it (colour and alpha apart), or the initial colour.
struct CombinerBuffer {
    using Rgba = std::array<int, 4>;

    explicit constexpr CombinerBuffer(Rgba initial) : next_(initial) {}

    // What PREVIOUS_BUFFER reads in the current stage.
    constexpr const Rgba& read() const { return read_; }

    // After a stage has written `output`: the next stage reads what this one would have read
    // next, and the stage's output, where it updates the buffer, is read the stage after.
    constexpr void after_stage(const Rgba& output, bool update_colour, bool update_alpha) {
        read_ = next_;
        if (update_colour) std::copy(output.begin(), output.begin() + 3, next_.begin());
        if (update_alpha) next_[3] = output[3];
    }

private:
    Rgba read_{0, 0, 0, 0};
    Rgba next_;
};

} // namespace passplan::runtime::pica
