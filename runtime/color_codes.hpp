#pragma once
// The colour codes of a framebuffer: four per pixel (r, g, b, a), each in its format's own
// bits. A format of at most 8 bits per channel keeps one byte per code, as a GPU's colour
// buffer of that format does, so a pass moves half the bytes it would with 16-bit codes;
// rgba16 keeps two bytes per code.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace passplan::runtime {

class ColorCodes {
public:
    ColorCodes() = default;
    // `count` codes, all 0; `wide`: 16-bit codes.
    ColorCodes(std::size_t count, bool wide) : wide_(wide) {
        if (wide) words_.assign(count, 0);
        else bytes_.assign(count, 0);
    }

    bool wide() const { return wide_; }
    std::size_t size() const { return wide_ ? words_.size() : bytes_.size(); }
    bool empty() const { return size() == 0; }

    std::uint32_t operator[](std::size_t index) const { return wide_ ? words_[index] : bytes_[index]; }
    void set(std::size_t index, std::uint32_t code) {
        if (wide_) words_[index] = std::uint16_t(code);
        else bytes_[index] = std::uint8_t(code);
    }

    // The storage itself, for the loops that move whole spans: bytes unless wide().
    std::uint8_t* bytes() { return bytes_.data(); }
    const std::uint8_t* bytes() const { return bytes_.data(); }
    std::uint16_t* words() { return words_.data(); }
    const std::uint16_t* words() const { return words_.data(); }

    // Replaces the codes (as many as given), keeping the width.
    void assign(const std::vector<std::uint16_t>& codes) {
        if (wide_) {
            words_ = codes;
            return;
        }
        bytes_.resize(codes.size());
        for (std::size_t i = 0; i < codes.size(); ++i) bytes_[i] = std::uint8_t(codes[i]);
    }

    // Every code widened to 16 bits (reports and comparisons that hold codes of any format).
    std::vector<std::uint16_t> to_words() const {
        if (wide_) return words_;
        return std::vector<std::uint16_t>(bytes_.begin(), bytes_.end());
    }

    friend bool operator==(const ColorCodes&, const ColorCodes&) = default;

private:
    bool wide_ = false;
    std::vector<std::uint8_t> bytes_;
    std::vector<std::uint16_t> words_;
};

} // namespace passplan::runtime
